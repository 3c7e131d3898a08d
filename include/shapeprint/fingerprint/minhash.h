// Min-hashing: m random permutations of the hash universe, approximated by 2-universal hashing
// pi_j(x) = (a_j x + b_j) mod p with p = 2^61 - 1; per permutation keep the winning hash.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "shapeprint/geometry/surface_point.h"

namespace shapeprint {

class MinHashFamily {
 public:
  static constexpr std::uint64_t kPrime = (std::uint64_t{1} << 61) - 1;

  /// m permutations with (a_j, b_j) drawn from `seed`: the same seed gives the same family.
  MinHashFamily(int m, std::uint64_t seed);

  int size() const { return static_cast<int>(a_.size()); }
  /// pi_j(hash): the rank the j-th "expert" gives to `hash` (smaller wins).
  std::uint64_t rank(int j, std::uint64_t hash) const { return rank_of_reduced(j, reduce(hash)); }

  /// `hash` mod p, all pi_j depends on: reduce once when ranking a hash under every permutation.
  static std::uint64_t reduce(unsigned __int128 x) {
    std::uint64_t r = static_cast<std::uint64_t>(x & kPrime) + static_cast<std::uint64_t>(x >> 61);
    r = (r & kPrime) + (r >> 61);
    return r >= kPrime ? r - kPrime : r;
  }
  /// pi_j of a hash already reduced by reduce().
  std::uint64_t rank_of_reduced(int j, std::uint64_t reduced) const {
    return reduce(static_cast<unsigned __int128>(a_[j]) * reduced + b_[j]);
  }

 private:
  std::vector<std::uint64_t> a_, b_;
};

/// The element min-hashing ranks: occurrence `occurrence` (1-based) of hash `hash`. Tagging each
/// copy of a repeated signature makes the multiset a set whose Jaccard index is exactly the
/// multiset resemblance sum min / sum max, so plain min-hash estimates it without bias.
std::uint64_t occurrence_key(std::uint64_t hash, std::uint32_t occurrence);

/// One fingerprint component: the winner of a permutation (a signature hash and which of its
/// occurrences), the signature's multiplicity in the shape's multiset, and the shingle it came
/// from (centre and normal), for overlap hints and alignment.
struct MinHashEntry {
  std::uint64_t hash = 0;
  std::uint32_t occurrence = 1;  ///< which copy of `hash` won (1..multiplicity)
  std::uint64_t rank = 0;        ///< pi_j(occurrence_key(hash, occurrence)); derived, not stored
  std::uint32_t multiplicity = 0;
  std::uint32_t shingle = 0;  ///< index of the sample that produced the winning copy
  Eigen::Vector3f centre = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
};

/// Min-hashes the multiset `hashes` (hashes[i] belongs to shingle i centred at samples[i]).
/// Returns family.size() entries; empty input gives an empty vector.
std::vector<MinHashEntry> min_hash(const std::vector<std::uint64_t>& hashes,
                                   const std::vector<SurfacePoint>& samples,
                                   const std::vector<Eigen::Vector3d>& shingle_normals,
                                   const MinHashFamily& family);

}  // namespace shapeprint
