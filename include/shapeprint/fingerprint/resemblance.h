// Resemblance r(S1, S2) = |S1 ∩ S2| / |S1 ∪ S2| of signature multisets: estimated from two
// fingerprints (paper, Section 3), or computed exactly from the full multisets as ground truth.
#pragma once

#include <cstdint>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/signatures/signature.h"

namespace shapeprint {

struct ResemblanceEstimate {
  double resemblance = 0.0;
  int matches = 0;  ///< components whose winning hashes agree
  int m = 0;
};

/// The paper's estimator, sum_j min(m1j, m2j) [f1j = f2j] / sum_j D_j, over the ranked elements.
/// Those are occurrence-tagged signatures (see occurrence_key), each of multiplicity one, so it is
/// matches / m: an unbiased estimate of the multiset resemblance to which the Chernoff bound of
/// Section 4 applies directly. Throws IncompatibleError for differing headers.
ResemblanceEstimate estimate_resemblance(const Fingerprint& a, const Fingerprint& b);

/// A multi-scale estimate (paper, Section 5.1): one estimate per shingle radius, and their mean,
/// which is the combined matches / (scales x m).
struct MultiScaleEstimate {
  std::vector<ResemblanceEstimate> scales;
  double combined = 0.0;
  int matches = 0;  ///< summed over scales
  int m = 0;        ///< summed over scales
};

/// Compares scale by scale; both need the same number of scales, each pair comparable (else
/// IncompatibleError).
MultiScaleEstimate estimate_resemblance(const std::vector<Fingerprint>& a,
                                        const std::vector<Fingerprint>& b);

/// Exact multiset resemblance sum_s min(m1, m2) / sum_s max(m1, m2); 0 when both are empty.
double exact_resemblance(const std::vector<Signature>& a, const std::vector<Signature>& b);

/// |A n B| / |A| for multisets of sizes `size_a`, `size_b` of resemblance r = |A n B| / |A u B|:
/// r (|A| + |B|) / ((1 + r) |A|), at most 1 (0 for an empty A).
double containment_estimate(double resemblance, double size_a, double size_b);

/// The m needed by the Chernoff bound of Section 4, Equation 5, for relative error `delta` with
/// probability 1 - eta at resemblance r: m >= 4 ln(2/eta) / (delta^2 r).
double chernoff_permutations(double r, double relative_error, double eta);

}  // namespace shapeprint
