// LSH banding over a min-hash vector (Broder 1997; Leskovec, Rajaraman, Ullman, "Mining of
// Massive Datasets", ch. 3): the m components are cut into b bands of r rows; two fingerprints
// become candidates when all r rows of at least one band agree, which happens with probability
// 1 - (1 - s^r)^b at resemblance s — an S-curve whose steep part sits near (1/b)^(1/r).
#pragma once

#include <cstdint>
#include <vector>

namespace shapeprint {

struct LshBands {
  int bands = 0;  ///< b
  int rows = 0;   ///< r; b * r <= m
  bool operator==(const LshBands&) const = default;
};

/// Probability that two fingerprints of resemblance `s` share at least one band.
double lsh_candidate_probability(double s, const LshBands& bands);

/// The (b, r) with b * r <= m that minimises the weighted error areas around `threshold`:
/// false_positive_weight * integral_0^t P(s) ds + false_negative_weight * integral_t^1 (1 - P(s))
/// ds (the rule MinHash-LSH libraries use). The default weights favour recall, since every
/// candidate is re-ranked exactly anyway. Throws std::invalid_argument for m < 1 or a threshold
/// outside (0, 1).
LshBands choose_lsh_bands(int m, double threshold, double false_positive_weight = 0.1,
                          double false_negative_weight = 0.9);

/// One 64-bit bucket key per band: a hash of the band's r components (and of the band index, so
/// equal rows in different bands do not collide). `keys` holds at least b * r components.
std::vector<std::uint64_t> band_keys(const std::vector<std::uint64_t>& keys, const LshBands& bands);

}  // namespace shapeprint
