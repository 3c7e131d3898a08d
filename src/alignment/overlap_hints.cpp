#include "shapeprint/alignment/overlap_hints.h"

#include <open3d/geometry/KDTreeFlann.h>

#include <set>

namespace shapeprint {

OverlapHints overlap_hints(const Fingerprint& a, const Fingerprint& b) {
  OverlapHints out;
  out.resemblance = estimate_resemblance(a, b);
  std::set<std::pair<std::uint32_t, std::uint32_t>> seen;
  for (std::size_t j = 0; j < a.entries.size(); ++j) {
    const MinHashEntry& x = a.entries[j];
    const MinHashEntry& y = b.entries[j];
    if (x.hash != y.hash || x.occurrence != y.occurrence) continue;
    if (!seen.insert({x.shingle, y.shingle}).second) continue;
    out.matches.push_back({x.shingle, y.shingle, x.centre, y.centre, x.normal, y.normal});
  }
  return out;
}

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
