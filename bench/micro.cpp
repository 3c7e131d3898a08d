// Micro-benchmarks (Google Benchmark) of the operations a query repeats: comparing two
// fingerprints, matching two key rows as the database does, and hashing one signature.
//
//   build/bench/micro [--benchmark_filter=REGEX]
#include <benchmark/benchmark.h>

#include <cstdint>
#include <random>
#include <vector>

#include "shapeprint/fingerprint/minhash.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/hashing/rabin_hash.h"
#include "shapeprint/retrieval/packed_fingerprints.h"

using namespace shapeprint;

namespace {

/// A fingerprint of m entries over random hashes; `shared` of them agree with `base`'s.
Fingerprint random_fingerprint(int m, double shared, const Fingerprint* base, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Fingerprint fp;
  fp.params.m = m;
  fp.entries.resize(m);
  for (int j = 0; j < m; ++j) {
    MinHashEntry& e = fp.entries[j];
    const bool same = base && std::uniform_real_distribution<double>(0, 1)(rng) < shared;
    e = same ? base->entries[j] : MinHashEntry{};
    if (!same) e.hash = rng(), e.occurrence = 1, e.multiplicity = 1;
  }
  return fp;
}

void EstimateResemblance(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const Fingerprint a = random_fingerprint(m, 0, nullptr, 1);
  const Fingerprint b = random_fingerprint(m, 0.3, &a, 2);
  for (auto _ : state) benchmark::DoNotOptimize(estimate_resemblance(a, b));
}
BENCHMARK(EstimateResemblance)->Arg(1000)->Arg(4000);

void MatchingKeys(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const Fingerprint a = random_fingerprint(m, 0, nullptr, 1);
  const std::vector<std::uint64_t> ka = min_hash_keys(a);
  const std::vector<std::uint64_t> kb = min_hash_keys(random_fingerprint(m, 0.3, &a, 2));
  for (auto _ : state) benchmark::DoNotOptimize(matching_keys(ka.data(), kb.data(), m));
}
BENCHMARK(MatchingKeys)->Arg(1000)->Arg(4000);

void RabinHashOfASignature(benchmark::State& state) {
  const RabinHash rabin(64);
  std::vector<std::uint8_t> signature(state.range(0));
  std::mt19937_64 rng(3);
  for (std::uint8_t& byte : signature) byte = static_cast<std::uint8_t>(rng());
  for (auto _ : state) benchmark::DoNotOptimize(rabin(signature));
}
BENCHMARK(RabinHashOfASignature)->Arg(6)->Arg(24);  // 4 x 6 bins x 2 bits; 8 x 12 x 3 (fragile)

}  // namespace

BENCHMARK_MAIN();
