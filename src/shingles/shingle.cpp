#include "shapeprint/shingles/shingle.h"

namespace shapeprint {

ShingleExtractor::ShingleExtractor(const SurfaceMeasure& measure)
    : measure_(measure), reached_(measure.num_patches(), 0) {}

const std::vector<int>& ShingleExtractor::extract(const SurfacePoint& centre, double rho) {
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
  shingle_.clear();
  const double rho2 = rho * rho;
  for (int patch : queue_) {
    const int first = measure_.patch_points[patch], last = measure_.patch_points[patch + 1];
    if (distance(patch) + measure_.patch_radii[patch] <= rho) {
      for (int i = first; i < last; ++i) shingle_.push_back(i);
    } else {
      for (int i = first; i < last; ++i)
        if ((measure_.points[i] - c).squaredNorm() <= rho2) shingle_.push_back(i);
    }
  }
  return shingle_;
}

}  // namespace shapeprint
