#include "shapeprint/geometry/principal_axes.h"

#include <Eigen/Eigenvalues>
#include <algorithm>

namespace shapeprint {

PrincipalAxes principal_axes(const std::vector<Eigen::Vector3d>& points) {
  PrincipalAxes out;
  for (const auto& p : points) out.mean += p;
  out.mean /= static_cast<double>(std::max<std::size_t>(1, points.size()));
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - out.mean) * (p - out.mean).transpose();
  out.axes = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(covariance).eigenvectors();
  return out;
}

}  // namespace shapeprint
