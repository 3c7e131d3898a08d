// Shingles: T_i = S ∩ B_rho(p_i), keeping only the connected piece that contains p_i.
#pragma once

#include <cstdint>
#include <vector>

#include "shapeprint/geometry/closest_point.h"
#include "shapeprint/geometry/surface_measure.h"

namespace shapeprint {

/// Extracts shingles from one measure. Holds per-call scratch space, so use one per thread.
class ShingleExtractor {
 public:
  explicit ShingleExtractor(const SurfaceMeasure& measure);

  /// Indices of the quadrature points of the shingle around `centre`: the points within `rho`
  /// whose node is reachable from `centre.node` through nodes that themselves reach into the ball.
  std::vector<int> extract(const SurfacePoint& centre, double rho);

 private:
  const SurfaceMeasure& measure_;
  std::vector<std::uint32_t> in_ball_;  // == stamp_ when the node has a point in the ball
  std::vector<std::uint32_t> reached_;  // == stamp_ when the search reached the node
  std::uint32_t stamp_ = 0;
  std::vector<int> ball_;
  std::vector<double> ball_d2_;
  std::vector<int> queue_;
};

}  // namespace shapeprint
