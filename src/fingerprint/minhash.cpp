#include "shapeprint/fingerprint/minhash.h"

#include <tbb/parallel_for.h>

#include <limits>
#include <random>
#include <unordered_map>

namespace shapeprint {
namespace {

std::uint64_t mod_mersenne61(unsigned __int128 x) {
  constexpr std::uint64_t p = MinHashFamily::kPrime;
  std::uint64_t r = static_cast<std::uint64_t>(x & p) + static_cast<std::uint64_t>(x >> 61);
  r = (r & p) + (r >> 61);
  return r >= p ? r - p : r;
}

}  // namespace

MinHashFamily::MinHashFamily(int m, std::uint64_t seed) : a_(m), b_(m) {
  std::mt19937_64 rng(seed ^ 0x6d696e68617368ULL);  // "minhash"
  std::uniform_int_distribution<std::uint64_t> pick_a(1, kPrime - 1), pick_b(0, kPrime - 1);
  for (int j = 0; j < m; ++j) {
    a_[j] = pick_a(rng);
    b_[j] = pick_b(rng);
  }
}

std::uint64_t MinHashFamily::rank(int j, std::uint64_t hash) const {
  const std::uint64_t x = mod_mersenne61(hash);
  return mod_mersenne61(static_cast<unsigned __int128>(a_[j]) * x + b_[j]);
}

std::vector<MinHashEntry> min_hash(const std::vector<std::uint64_t>& hashes,
                                   const std::vector<SurfacePoint>& samples,
                                   const std::vector<Eigen::Vector3d>& shingle_normals,
                                   const MinHashFamily& family) {
  if (hashes.empty()) return {};
  struct Group {
    std::uint32_t count = 0;
    std::uint32_t first = 0;
  };
  std::unordered_map<std::uint64_t, Group> groups;
  for (std::uint32_t i = 0; i < hashes.size(); ++i) {
    auto [it, inserted] = groups.try_emplace(hashes[i], Group{0, i});
    ++it->second.count;
  }
  std::vector<std::uint64_t> distinct;
  distinct.reserve(groups.size());
  for (const auto& [h, g] : groups) distinct.push_back(h);

  std::vector<MinHashEntry> entries(family.size());
  tbb::parallel_for(0, family.size(), [&](int j) {
    std::uint64_t best_rank = std::numeric_limits<std::uint64_t>::max(), best_hash = 0;
    for (std::uint64_t h : distinct) {
      std::uint64_t r = family.rank(j, h);
      if (r < best_rank || (r == best_rank && h < best_hash)) {
        best_rank = r;
        best_hash = h;
      }
    }
    const Group& g = groups.at(best_hash);
    MinHashEntry& e = entries[j];
    e.hash = best_hash;
    e.rank = best_rank;
    e.multiplicity = g.count;
    e.shingle = g.first;
    e.centre = samples[g.first].position.cast<float>();
    e.normal = shingle_normals[g.first].cast<float>();
  });
  return entries;
}

}  // namespace shapeprint
