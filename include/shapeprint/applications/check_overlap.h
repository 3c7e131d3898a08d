// Checking where and how well two shapes overlap (what `overlap` reports): the agreeing
// min-hashes, the geometrically consistent ones, the rigid motion they verify and, when both
// shapes are at hand, an ICP check of that motion by align's acceptance test.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/applications/compare_matrix.h"
#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

struct OverlapCheckOptions {
  VerifyOptions verify;           ///< tolerance <= 0: 2 delta of the fingerprints
  SurfaceOverlapOptions surface;  ///< of the verified overlap
  /// Measure the verified overlap (OverlapCheck::surface; tens of ms, where the rest of a check
  /// without shapes takes a fraction of one).
  bool measure_surface = true;
  /// Of the ICP check; voxel_size <= 0: 1 % of the larger diagonal (default_voxel_size).
  RegistrationOptions registration;
  /// Compute the vertices of each shape inside the likely overlap (OverlapRegion).
  bool regions = false;
  /// When both shapes are given, also register them as `align` registers a pair
  /// (OverlapCheck::registered): seconds, not milliseconds.
  bool register_shapes = false;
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
  /// The consensus of the same-component matches (verify_matches): its motion is the start of the
  /// ICP check and the registration, as `align` starts from it.
  VerifiedOverlap verified;
  /// The verified overlap (verified_surface_overlap): what `overlap` reports as "verified"; 0
  /// without OverlapCheckOptions::measure_surface.
  SurfaceOverlap surface;
  /// ICP from the consensus motion with the acceptance test: when both shapes were given and the
  /// motion has at least kMinMotionInliers inliers.
  std::optional<PairRegistration> checked;
  /// With OverlapCheckOptions::register_shapes and both shapes: register_pair from the consensus
  /// motion (when it has kMinMotionInliers inliers), else FPFH + RANSAC on the points within rho
  /// of the matched shingles, with every acceptance test of `align`, ambiguity included.
  std::optional<PairRegistration> registered;
  /// When `registered` is accepted: the overlap measured in its pose, the smaller of the two
  /// shares of either cloud's (voxel-downsampled) points within the ICP distance of the other
  /// (as align's `overlaps`); else 0.
  double registered_overlap = 0.0;
  /// With OverlapCheckOptions::regions, for each shape given.
  std::optional<OverlapRegion> region_a, region_b;
};

/// `a` and `b` must be comparable single-scale fingerprints (IncompatibleError otherwise);
/// `surface_a` / `surface_b` (may be null) are the shapes they were made of.
OverlapCheck check_overlap(const Fingerprint& a, const Fingerprint& b, const Surface* surface_a,
                           const Surface* surface_b, const OverlapCheckOptions& options = {});

/// The checked fitness as `overlap` reports it: the ICP fitness when the pose passed, else 0.
double checked_fitness(const OverlapCheck& check);
/// The registered fitness as `overlap` reports it: the fitness of an accepted pose, else 0.
double registered_fitness(const OverlapCheck& check);

/// The best evidence of how much two shapes overlap (what `matrix --score evidence` writes):
/// the overlap measured in the registered pose when a registration was accepted, else the
/// fingerprints' consensus (verify_matches; the score chosen on the test bed's development half,
/// before the verified overlap existed). A
/// refused registration does not show that the shapes are apart (a cup's views slide, a gear's fit
/// in two poses), so refused pairs keep their fingerprints' evidence instead of all scoring 0.
double overlap_evidence(const OverlapCheck& check);

/// {a, b (the names given), resemblance, matches, m, pairs: [{a: [x,y,z], b: [x,y,z]}],
/// consistent_pairs, verified and verified_transform (4 x 4 rows, a onto b), consensus,
/// consensus_pairs and transform (the consensus motion); checked and
/// checked_transform, registered..., evidence, region_fraction_a/b when the check has them}:
/// what `overlap --json` prints and `serve` answers.
nlohmann::json to_json(const OverlapCheck& check, const std::string& a, const std::string& b);

/// Of every two shapes, registered as `overlap --register` registers them.
struct RegisteredMatrices {
  std::vector<std::vector<double>> fitness;   ///< registered_fitness
  std::vector<std::vector<double>> evidence;  ///< overlap_evidence
};

/// Every two shapes (`fingerprints[i]` single-scale, of `shapes[i]`), the earlier registered
/// onto the later and the matrices made symmetric; 1 on the diagonal. The voxel, when options
/// leave it 0, is 1 % of the largest shape's diagonal for all pairs, as `align` chooses it.
/// Pairs are registered in parallel; each repeats exactly.
RegisteredMatrices registered_matrix(const std::vector<Fingerprint>& fingerprints,
                                     const std::vector<Surface>& shapes,
                                     OverlapCheckOptions options = {});

/// The matrix of `score` (what `matrix --score` writes): compare_matrix's, or for a score that
/// needs_shapes, the one asked for of registered_matrix (`shapes[i]` the shape of the
/// single-scale `fingerprints[i]`; std::invalid_argument when they are missing or multi-scale).
std::vector<std::vector<double>> score_matrix(
    const std::vector<std::vector<Fingerprint>>& fingerprints, const std::vector<Surface>& shapes,
    MatrixScore score);

}  // namespace shapeprint
