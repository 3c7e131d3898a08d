// The query side of a fingerprint collection: each fingerprint reduced to its m min-hash keys
// (the winning hash tagged with its occurrence, see occurrence_key), stored row by row so that an
// exhaustive query is one tight pass over memory. Queries answer with the resemblance estimate of
// estimate_resemblance(): matching keys / m. (The banding index over them: lsh_index.h.)
#pragma once

#include <cstdint>
#include <vector>

#include "shapeprint/fingerprint/fingerprint.h"

namespace shapeprint {

/// The m keys of a fingerprint: occurrence_key(hash, occurrence) per component, or the compact
/// keys of a compact fingerprint (compact_fingerprint.h).
std::vector<std::uint64_t> min_hash_keys(const Fingerprint& fingerprint);

/// Matching components of two key vectors of equal length.
int matching_keys(const std::uint64_t* a, const std::uint64_t* b, int m);

struct Match {
  std::int64_t id = 0;  ///< the caller's identifier of the stored fingerprint
  int matches = 0;      ///< components that agree
  double resemblance = 0.0;
};

/// Best first, ties by id; keeps those with resemblance >= `min_resemblance`, at most `top`.
void rank_matches(std::vector<Match>& matches, std::size_t top, double min_resemblance);

class PackedFingerprints {
 public:
  /// Rows of m keys of `key_bits` bits each (64: whole keys; a store's: kCompactKeyBits).
  explicit PackedFingerprints(int m, int key_bits = 64) : m_(m), key_bits_(key_bits) {}

  /// Appends one fingerprint's keys (keys.size() must be m).
  void add(std::int64_t id, const std::vector<std::uint64_t>& keys);
  void reserve(std::size_t rows);
  std::size_t size() const { return ids_.size(); }
  int m() const { return m_; }
  int key_bits() const { return key_bits_; }
  std::int64_t id(std::size_t row) const { return ids_[row]; }
  const std::uint64_t* keys(std::size_t row) const { return keys_.data() + row * m_; }

  /// Every stored fingerprint compared with `query` (all cores), ranked by rank_matches().
  /// std::invalid_argument for a query of another length or with keys wider than key_bits (whole
  /// keys against a store's compact ones: use FingerprintStore::stored_keys).
  std::vector<Match> query(const std::vector<std::uint64_t>& query, std::size_t top,
                           double min_resemblance) const;

  /// Only the given rows, e.g. an index's candidates.
  std::vector<Match> rerank(const std::vector<std::uint64_t>& query,
                            const std::vector<std::size_t>& rows, std::size_t top,
                            double min_resemblance) const;

 private:
  void check_query(const std::vector<std::uint64_t>& query) const;
  int m_;
  int key_bits_;
  std::vector<std::int64_t> ids_;
  std::vector<std::uint64_t> keys_;  // size() x m, row-major
};

/// Estimated resemblance of every pair of rows (all cores): n x n, ones on the diagonal.
std::vector<std::vector<double>> resemblance_matrix(const PackedFingerprints& fingerprints);

}  // namespace shapeprint
