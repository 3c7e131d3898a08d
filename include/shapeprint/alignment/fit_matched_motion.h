// The motion that the overlap hints of two fingerprints agree on: a rigid motion, or a
// reflection followed by one, putting the matched shingle centres of one shape on the other's.
// A reflection that explains the matches better than any rigid motion says that one shape is a
// mirror image of the other, which resemblance alone cannot (spin images do not see handedness).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "shapeprint/alignment/overlap_hints.h"

namespace shapeprint {

struct MatchedMotion {
  bool found = false;                                    ///< at least min_inliers matches fit it
  Eigen::Matrix4d a_to_b = Eigen::Matrix4d::Identity();  ///< x_b = R x_a + t, R orthogonal
  bool mirrored = false;                                 ///< det R = -1
  int inliers = 0;                                       ///< matches within the tolerance under it
  /// The most matches any motion of the other handedness fits: close to `inliers` when the shape
  /// is mirror-symmetric, so that handedness cannot be told.
  int other_handedness_inliers = 0;
};

struct MotionFitOptions {
  double tolerance = 0.0;  ///< distance within which a matched centre fits (> 0, e.g. 2 delta)
  int min_inliers = 6;     ///< fewer fitting matches: no motion found
  /// A reflection is reported only when it fits this many times the matches of the best rigid
  /// motion (mirror-symmetric shapes fit both about equally).
  double handedness_ratio = 1.5;
  int trials = 300;        ///< RANSAC triples per handedness
  std::uint64_t seed = 1;  ///< of the triples, so a fit repeats
};

/// RANSAC over triples of `matches` for each handedness, refined on the inliers (Kabsch, via
/// Eigen::umeyama on the reflected centres for the improper motion). Throws
/// std::invalid_argument for a non-positive tolerance.
MatchedMotion fit_matched_motion(const std::vector<MatchedShingle>& matches,
                                 const MotionFitOptions& options);

}  // namespace shapeprint
