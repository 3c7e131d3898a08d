#include "shapeprint/shingles/shingle.h"

namespace shapeprint {

std::vector<int> Shingle::points(const SurfaceMeasure& measure) const {
  std::vector<int> out;
  for_each_point(measure, rho, [&](int i) { out.push_back(i); });
  return out;
}

ShingleExtractor::ShingleExtractor(const SurfaceMeasure& measure)
    : measure_(measure), reached_(measure.num_patches(), 0) {}

const Shingle& ShingleExtractor::extract(const SurfacePoint& centre, double rho) {
  ++stamp_;
  const Eigen::Vector3d& c = centre.position;
  auto distance = [&](int patch) { return (measure_.patch_centres[patch] - c).norm(); };
  const int start = measure_.patch[centre.node];
  queue_.assign(1, start);
  reached_[start] = stamp_;
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int n = queue_[head];
    for (int k = measure_.patch_offsets[n]; k < measure_.patch_offsets[n + 1]; ++k) {
      const int m = measure_.patch_adjacency[k];
      if (reached_[m] != stamp_ && distance(m) <= rho + measure_.patch_radii[m]) {
        reached_[m] = stamp_;
        queue_.push_back(m);
      }
    }
  }
  shingle_.centre = c;
  shingle_.rho = rho;
  shingle_.runs.clear();
  for (int patch : queue_) {
    const double d = distance(patch), r = measure_.patch_radii[patch];
    shingle_.runs.push_back(
        {measure_.patch_points[patch], measure_.patch_points[patch + 1], d - r, d + r <= rho});
  }
  return shingle_;
}

}  // namespace shapeprint
