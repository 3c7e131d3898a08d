#include "shapeprint/shingles/shingle.h"

namespace shapeprint {

ShingleExtractor::ShingleExtractor(const SurfaceMeasure& measure)
    : measure_(measure), in_ball_(measure.num_nodes(), 0), reached_(measure.num_nodes(), 0) {}

std::vector<int> ShingleExtractor::extract(const SurfacePoint& centre, double rho) {
  ++stamp_;
  measure_.tree->SearchRadius(centre.position, rho, ball_, ball_d2_);
  for (int i : ball_) in_ball_[measure_.node[i]] = stamp_;
  in_ball_[centre.node] = stamp_;

  queue_.assign(1, centre.node);
  reached_[centre.node] = stamp_;
  for (std::size_t head = 0; head < queue_.size(); ++head) {
    const int n = queue_[head];
    for (int k = measure_.adjacency_offsets[n]; k < measure_.adjacency_offsets[n + 1]; ++k) {
      const int m = measure_.adjacency[k];
      if (in_ball_[m] == stamp_ && reached_[m] != stamp_) {
        reached_[m] = stamp_;
        queue_.push_back(m);
      }
    }
  }
  std::vector<int> shingle;
  shingle.reserve(ball_.size());
  for (int i : ball_)
    if (reached_[measure_.node[i]] == stamp_) shingle.push_back(i);
  return shingle;
}

}  // namespace shapeprint
