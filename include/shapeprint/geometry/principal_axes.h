// The principal axes of a point set: its mean and the eigenvectors of its scatter matrix.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace shapeprint {

struct PrincipalAxes {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  /// Unit axes as columns, by increasing spread (column 2 the largest).
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

/// The mean of `points` (zero for none) and the eigenvectors of their scatter about it.
PrincipalAxes principal_axes(const std::vector<Eigen::Vector3d>& points);

}  // namespace shapeprint
