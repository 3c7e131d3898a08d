// Shingles: T_i = S ∩ B_rho(p_i), keeping only the connected piece that contains p_i.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/geometry/surface_point.h"

namespace shapeprint {

/// What a shingle is around each sample.
struct ShingleOptions {
  double rho = 0.0;            ///< shingle radius (absolute length, rho >> delta)
  double normal_radius = 0.0;  ///< radius of the smoothed normal its spin image is taken about
  bool flip_normals = false;   ///< complement fingerprint: normals flipped before spin images
  bool operator==(const ShingleOptions&) const = default;
};

/// A shingle as runs of the measure's point array, one run per patch the search reached, so
/// consumers walk contiguous memory instead of an index list.
struct Shingle {
  struct Run {
    int first = 0, last = 0;  ///< points [first, last) of one patch
    double nearest = 0;       ///< lower bound on the distance of its points from the centre
    bool whole = false;       ///< every point of the run lies in the ball
  };
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double rho = 0;
  std::vector<Run> runs;

  /// Calls f(i) for every point i of the shingle within min(radius, rho) of the centre, in
  /// run order. The test is the one `points()` uses, so every consumer sees the same points.
  template <class F>
  void for_each_point(const SurfaceMeasure& measure, double radius, F&& f) const {
    radius = std::min(radius, rho);
    const double r2 = radius * radius;
    for (const Run& run : runs) {
      if (run.nearest > radius) continue;
      if (run.whole && radius == rho) {
        for (int i = run.first; i < run.last; ++i) f(i);
      } else {
        // The points inside are listed first and visited after, in the same order: a branch
        // on the distance test would be mispredicted often in a run the ball cuts.
        constexpr int kChunk = 32;
        int inside[kChunk];
        for (int from = run.first; from < run.last; from += kChunk) {
          const int to = std::min(run.last, from + kChunk);
          int count = 0;
          for (int i = from; i < to; ++i) {
            inside[count] = i;
            count += (measure.points[i] - centre).squaredNorm() <= r2;
          }
          for (int c = 0; c < count; ++c) f(inside[c]);
        }
      }
    }
  }

  /// Indices of the shingle's points, in run order.
  std::vector<int> points(const SurfaceMeasure& measure) const;
};

/// Extracts shingles from one measure. Holds per-call scratch space, so use one per thread.
class ShingleExtractor {
 public:
  explicit ShingleExtractor(const SurfaceMeasure& measure);

  /// The shingle around `centre`: the points within `rho` of patches reachable from the patch
  /// of `centre.node` through patches that reach into the ball. Connectivity is thus resolved
  /// at the patch size (SurfaceMeasureOptions::patch_size). Valid until the next call.
  const Shingle& extract(const SurfacePoint& centre, double rho);

 private:
  const SurfaceMeasure& measure_;
  std::vector<std::uint32_t> reached_;  // == stamp_ when the search reached the patch
  std::uint32_t stamp_ = 0;
  std::vector<int> queue_;
  Shingle shingle_;
};

}  // namespace shapeprint
