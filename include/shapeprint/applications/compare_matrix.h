// Comparing shapes: the pairwise score matrix of many fingerprints (paper, Figure 5; what
// `matrix` prints) and the exact resemblance of two shapes (what `exact` prints).
#pragma once

#include <string>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/pipeline/resource_limits.h"

namespace shapeprint {

enum class MatrixScore {
  /// The estimated resemblance; of several scales, matches over all of them / (scales x m).
  Resemblance,
  /// verified_surface_overlap: the share of either fingerprint's shingle centres that the best
  /// motion their matches propose lays onto the other's surface (single scale)
  Verified,
  /// Of shapes, not fingerprints (score_matrix in check_overlap.h): the fitness of a pair
  /// registered as `align` registers it, else 0.
  Registered,
  Evidence,  ///< of shapes: overlap_evidence (check_overlap.h)
};

/// Whether `score` registers the shapes themselves (Registered, Evidence).
bool needs_shapes(MatrixScore score);

/// "resemblance", "verified", "registered" or "evidence"; std::invalid_argument for another.
MatrixScore matrix_score_from_string(const std::string& name);
const char* to_string(MatrixScore score);

/// scores[i][j] for every two of `fingerprints` (each a shape's scales; 1 on the diagonal).
/// Throws IncompatibleError naming the first pair that cannot be compared, and
/// std::invalid_argument for the verified score of multi-scale fingerprints and for a score that
/// needs the shapes.
std::vector<std::vector<double>> compare_matrix(
    const std::vector<std::vector<Fingerprint>>& fingerprints, MatrixScore score);

/// The exact resemblance of two shapes' whole signature multisets, per scale and their mean (as
/// compare combines several scales).
struct ExactComparison {
  std::vector<double> per_scale;               ///< one per entry of `scales`
  double resemblance = 0.0;                    ///< their mean
  std::size_t shingles_a = 0, shingles_b = 0;  ///< at the last scale
};
ExactComparison compare_exactly(const Surface& a, const Surface& b,
                                const std::vector<FingerprintParams>& scales,
                                const ResourceLimits& limits = {});

}  // namespace shapeprint
