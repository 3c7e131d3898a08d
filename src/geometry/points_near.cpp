#include "shapeprint/geometry/points_near.h"

#include <open3d/geometry/KDTreeFlann.h>

namespace shapeprint {

std::vector<bool> points_near(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<Eigen::Vector3d>& centres, double radius) {
  std::vector<bool> near(points.size(), false);
  if (centres.empty() || points.empty()) return near;
  Eigen::MatrixXd data(3, points.size());
  for (std::size_t i = 0; i < points.size(); ++i) data.col(i) = points[i];
  const open3d::geometry::KDTreeFlann tree(data);
  std::vector<int> found;
  std::vector<double> d2;
  for (const Eigen::Vector3d& c : centres) {
    tree.SearchRadius(c, radius, found, d2);
    for (int i : found) near[i] = true;
  }
  return near;
}

}  // namespace shapeprint
