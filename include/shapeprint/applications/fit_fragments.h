// Fitting two fragments of a broken object together (paper, Figure 9): B is fingerprinted with
// flipped normals (its complement), so that its fracture face resembles A's; the agreeing
// shingles seed a registration of B, normals flipped, onto A.
#pragma once

#include <vector>

#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/pipeline/resource_limits.h"

namespace shapeprint {

/// The registration defaults of fragment fitting: only the fracture faces meet, so less of the
/// smaller fragment finds a partner than in a scan overlap (min_fitness 0.1 instead of 0.3).
RegistrationOptions fragment_registration_defaults();

/// The batch options of fragment fitting: make_fragments_preset (rho 10 %).
BatchOptions fragment_batch_defaults();

struct FragmentOptions {
  /// voxel_size <= 0: 1 % of the larger diagonal (default_voxel_size).
  RegistrationOptions registration = fragment_registration_defaults();
  ResourceLimits limits;
};

struct FragmentFit {
  OverlapHints hints;                      ///< A's fingerprint against B's complement
  std::vector<MatchedShingle> consistent;  ///< of those, matches consistent within rho / 2
  double plain_resemblance = 0.0;          ///< A against B's ordinary fingerprint, for comparison
  PairRegistration registration;           ///< B (normals flipped) onto A; `accepted` says it fits
  double voxel_size = 0.0;                 ///< of the registration
  Surface points_a, points_b;  ///< as oriented clouds, B's normals flipped, each in its frame
  /// B's complement did not fit onto A and A's complement fitted onto B instead (`hints` and
  /// `consistent` are then that attempt's; `registration` still takes B into A's frame).
  bool roles_swapped = false;
  /// When neither way fitted: why A's complement onto B was refused (`registration.refusal` says
  /// why B's onto A was).
  Refusal swapped_refusal = Refusal::None;
};

/// `params` (one scale) fingerprints both fragments, B's with flipped normals, and registers B
/// onto A; when that is refused, the roles are swapped, so the order of the fragments does not
/// decide whether they fit.
FragmentFit fit_fragments(const Surface& a, const Surface& b, const FingerprintParams& params,
                          const FragmentOptions& options = {});

}  // namespace shapeprint
