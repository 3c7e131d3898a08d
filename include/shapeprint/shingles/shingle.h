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
  /// of patches reachable from the patch of `centre.node` through patches that reach into the
  /// ball. Connectivity is thus resolved at the patch size (SurfaceMeasureOptions::patch_size).
  /// The result stays valid until the next call.
  const std::vector<int>& extract(const SurfacePoint& centre, double rho);

 private:
  const SurfaceMeasure& measure_;
  std::vector<std::uint32_t> reached_;  // == stamp_ when the search reached the patch
  std::uint32_t stamp_ = 0;
  std::vector<int> queue_;
  std::vector<int> shingle_;
};

}  // namespace shapeprint
