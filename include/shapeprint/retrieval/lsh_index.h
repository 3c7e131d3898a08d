// An in-memory LSH banding index over a PackedFingerprints (paper, Section 5, "Database
// Classification and Retrieval"): the candidates of a query, to be re-ranked exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "shapeprint/retrieval/lsh_bands.h"
#include "shapeprint/retrieval/packed_fingerprints.h"

namespace shapeprint {

/// An in-memory banding index over all rows of a PackedFingerprints, built at once: per band, the
/// rows' bucket keys sorted (12 bytes per row and band), so a query is b binary searches.
class LshIndex {
 public:
  LshIndex(const PackedFingerprints& fingerprints, const LshBands& bands);

  /// Rows sharing at least one band bucket with `keys`, each once, ascending.
  std::vector<std::size_t> candidates(const std::vector<std::uint64_t>& keys) const;
  const LshBands& bands() const { return bands_; }

 private:
  LshBands bands_;
  std::vector<std::vector<std::uint64_t>> buckets_;  // per band, sorted
  std::vector<std::vector<std::uint32_t>> rows_;     // per band, the row of each bucket entry
};

}  // namespace shapeprint
