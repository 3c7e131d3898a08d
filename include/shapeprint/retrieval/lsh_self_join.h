// The LSH self-join of a fingerprint collection: every pair of rows that share a band bucket,
// found by sorting each band's bucket keys, so the cost grows with the rows plus the candidate
// pairs instead of with all n^2 / 2 pairs (Leskovec, Rajaraman, Ullman, "Mining of Massive
// Datasets", ch. 3). The candidates are then re-ranked exactly by the caller.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "shapeprint/retrieval/lsh_bands.h"
#include "shapeprint/retrieval/packed_fingerprints.h"

namespace shapeprint {

/// A pair of rows, first < second.
using RowPair = std::pair<std::uint32_t, std::uint32_t>;

/// Every pair of rows of `fingerprints` whose r components agree in at least one of the b bands,
/// each once, in ascending order. A pair of resemblance s is found with probability
/// lsh_candidate_probability(s, bands). Throws std::invalid_argument for more than 2^32 rows or a
/// banding longer than m.
std::vector<RowPair> lsh_candidate_pairs(const PackedFingerprints& fingerprints,
                                         const LshBands& bands);

}  // namespace shapeprint
