#include "shapeprint/fingerprint/minhash.h"

#include <tbb/parallel_for.h>

#include <limits>
#include <random>
#include <unordered_map>

#include "shapeprint/util/invariant_random.h"

namespace shapeprint {

MinHashFamily::MinHashFamily(int m, std::uint64_t seed) : a_(m), b_(m) {
  std::mt19937_64 rng(seed ^ 0x6d696e68617368ULL);  // "minhash"
  std::uniform_int_distribution<std::uint64_t> pick_a(1, kPrime - 1), pick_b(0, kPrime - 1);
  for (int j = 0; j < m; ++j) {
    a_[j] = pick_a(rng);
    b_[j] = pick_b(rng);
  }
}

std::uint64_t occurrence_key(std::uint64_t hash, std::uint32_t occurrence) {
  return occurrence == 1 ? hash : hash_combine(hash, occurrence);
}

std::vector<MinHashEntry> min_hash(const std::vector<std::uint64_t>& hashes,
                                   const std::vector<SurfacePoint>& samples,
                                   const std::vector<Eigen::Vector3d>& shingle_normals,
                                   const MinHashFamily& family) {
  if (hashes.empty()) return {};
  // Samples come in a rigid- and order-invariant sequence, so "the k-th shingle with hash h"
  // names the same copy in a moved or re-saved shape.
  std::unordered_map<std::uint64_t, std::uint32_t> multiplicity;
  std::vector<std::uint32_t> occurrence(hashes.size());
  for (std::size_t i = 0; i < hashes.size(); ++i) occurrence[i] = ++multiplicity[hashes[i]];
  std::vector<std::uint64_t> keys(hashes.size());
  for (std::size_t i = 0; i < hashes.size(); ++i)
    keys[i] = occurrence_key(hashes[i], occurrence[i]);
  std::vector<std::uint64_t> reduced(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) reduced[i] = MinHashFamily::reduce(keys[i]);

  std::vector<MinHashEntry> entries(family.size());
  tbb::parallel_for(0, family.size(), [&](int j) {
    std::uint64_t best_rank = std::numeric_limits<std::uint64_t>::max();
    std::size_t best = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      const std::uint64_t r = family.rank_of_reduced(j, reduced[i]);
      if (r < best_rank || (r == best_rank && keys[i] < keys[best])) {
        best_rank = r;
        best = i;
      }
    }
    MinHashEntry& e = entries[j];
    e.hash = hashes[best];
    e.occurrence = occurrence[best];
    e.rank = best_rank;
    e.multiplicity = multiplicity.at(hashes[best]);
    e.shingle = static_cast<std::uint32_t>(best);
    e.centre = samples[best].position.cast<float>();
    e.normal = shingle_normals[best].cast<float>();
  });
  return entries;
}

}  // namespace shapeprint
