#include "shapeprint/alignment/centre_coverage.h"

#include <algorithm>
#include <set>

#include "shapeprint/geometry/points_near.h"

namespace shapeprint {
namespace {

/// One centre per winning shingle: a shingle that won several components counts once.
std::vector<Eigen::Vector3d> distinct_centres(const Fingerprint& f) {
  std::set<std::uint32_t> seen;
  std::vector<Eigen::Vector3d> out;
  for (const MinHashEntry& e : f.entries)
    if (seen.insert(e.shingle).second) out.push_back(e.centre.cast<double>());
  return out;
}

}  // namespace

double centre_coverage(const Fingerprint& a, const Fingerprint& b, const Eigen::Matrix4d& a_to_b,
                       double tolerance) {
  std::vector<Eigen::Vector3d> moved = distinct_centres(a);
  if (moved.empty() || b.entries.empty()) return 0.0;
  for (Eigen::Vector3d& p : moved)
    p = a_to_b.topLeftCorner<3, 3>() * p + a_to_b.topRightCorner<3, 1>();
  const std::vector<bool> near = points_near(moved, distinct_centres(b), tolerance);
  return static_cast<double>(std::count(near.begin(), near.end(), true)) /
         static_cast<double>(moved.size());
}

}  // namespace shapeprint
