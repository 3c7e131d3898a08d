// A ball query over a point set: which points lie near any of a few centres (e.g. the union of
// matched shingles, balls of radius rho around their centres, on one shape).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace shapeprint {

/// Flags the `points` within `radius` of any of `centres` (a k-d tree over `points`).
std::vector<bool> points_near(const std::vector<Eigen::Vector3d>& points,
                              const std::vector<Eigen::Vector3d>& centres, double radius);

}  // namespace shapeprint
