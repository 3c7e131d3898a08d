// Checking where and how well two shapes overlap (what `overlap` reports): the agreeing
// min-hashes, the geometrically consistent ones, the rigid motion they verify and, when both
// shapes are at hand, an ICP check of that motion by align's acceptance test.
#pragma once

#include <optional>
#include <vector>

#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

struct OverlapCheckOptions {
  VerifyOptions verify;  ///< tolerance <= 0: 2 delta of the fingerprints
  /// Of the ICP check; voxel_size <= 0: 1 % of the larger diagonal (default_voxel_size).
  RegistrationOptions registration;
  /// Compute the vertices of each shape inside the likely overlap (OverlapRegion).
  bool regions = false;
};

/// The vertices of one shape near its matched shingles (balls of rho around their centres).
struct OverlapRegion {
  std::vector<bool> consistent;  ///< within rho of a consistent matched centre
  std::vector<bool> matched;     ///< within rho of any matched centre
  double share = 0.0;            ///< of the vertices, those in `consistent`
};

struct OverlapCheck {
  OverlapHints hints;
  /// The matches keeping their mutual distances within rho / 2 (consistent_matches).
  std::vector<MatchedShingle> consistent;
  VerifiedOverlap verified;
  /// ICP from the verified motion with the acceptance test: when both shapes were given and the
  /// motion has at least kMinMotionInliers inliers.
  std::optional<PairRegistration> checked;
  /// With OverlapCheckOptions::regions, for each shape given.
  std::optional<OverlapRegion> region_a, region_b;
};

/// `a` and `b` must be comparable single-scale fingerprints (IncompatibleError otherwise);
/// `surface_a` / `surface_b` (may be null) are the shapes they were made of.
OverlapCheck check_overlap(const Fingerprint& a, const Fingerprint& b, const Surface* surface_a,
                           const Surface* surface_b, const OverlapCheckOptions& options = {});

/// The checked fitness as `overlap` reports it: the ICP fitness when the pose passed, else 0.
double checked_fitness(const OverlapCheck& check);

}  // namespace shapeprint
