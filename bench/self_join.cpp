// The LSH self-join at scale (issue 30, part 5): n synthetic fingerprints (random min-hash keys
// over a shared background, as the retrieval benchmark makes them) with planted near-duplicate
// pairs of resemblance 0.5-0.95, joined by lsh_candidate_pairs and re-ranked exactly. Prints the
// time, the peak memory, the candidate pairs and the recall of the planted pairs at r >= 0.5.
//
//   build/bench/self_join [--n 1000000] [--m 1000] [--plant-every 100] [--threshold 0.5]
#include <sys/resource.h>
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <random>

#include "report_errors.h"
#include "shapeprint/retrieval/lsh_self_join.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

double peak_gib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KiB
}

int bench_main(int argc, char** argv) {
  CLI::App app("the LSH self-join over many synthetic fingerprints with planted pairs");
  std::size_t n = 1000000;
  int m = 1000, plant_every = 100;
  double threshold = 0.5, background = 0.02;
  app.add_option("--n", n, "fingerprints")->check(CLI::Range(std::size_t{2}, std::size_t{1} << 31));
  app.add_option("--m", m, "fingerprint length")->check(CLI::Range(1, 100000));
  app.add_option("--plant-every", plant_every, "one planted pair per this many fingerprints")
      ->check(CLI::Range(2, 1000000));
  app.add_option("--threshold", threshold, "resemblance the banding is chosen for")
      ->check(CLI::Range(0.01, 0.99));
  app.add_option("--background", background, "share of components from a common background")
      ->check(CLI::Range(0.0, 0.5));
  CLI11_PARSE(app, argc, argv);

  const auto start = std::chrono::steady_clock::now();
  auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::mt19937_64 common_rng(7);
  const std::vector<std::uint64_t> common = fixtures::synthetic_keys(common_rng, m, nullptr, 0);
  // Rows in blocks of plant_every, each generated from its own seed so the set repeats; the
  // first two rows of a block are a planted pair.
  PackedFingerprints packed(m);
  packed.reserve(n);
  std::vector<std::vector<std::uint64_t>> block_keys;
  for (std::size_t first = 0; first < n; first += plant_every) {
    const std::size_t rows = std::min<std::size_t>(plant_every, n - first);
    block_keys.assign(rows, {});
    tbb::parallel_for(std::size_t{0}, rows, [&](std::size_t k) {
      if (k == 1) return;  // derived from row 0 below
      std::mt19937_64 rng(first + k + 1);
      block_keys[k] = fixtures::synthetic_keys(rng, m, nullptr, 0, &common, background);
    });
    if (rows > 1) {
      std::mt19937_64 rng(first + 2);
      const double shared = std::uniform_real_distribution<double>(0.5, 0.95)(rng);
      block_keys[1] = fixtures::synthetic_keys(rng, m, &block_keys[0], shared, &common, background);
    }
    for (std::size_t k = 0; k < rows; ++k)
      packed.add(static_cast<std::int64_t>(first + k), block_keys[k]);
  }
  const double made = seconds();
  const LshBands bands = choose_lsh_bands(m, threshold);
  const std::vector<RowPair> candidates = lsh_candidate_pairs(packed, bands);
  // Exact re-ranking of every candidate; count the planted pairs found at r >= threshold.
  std::atomic<std::size_t> related{0}, planted_found{0};
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t k) {
    const auto [a, b] = candidates[k];
    const double r = matching_keys(packed.keys(a), packed.keys(b), m) / static_cast<double>(m);
    if (r < threshold) return;
    ++related;
    if (b == a + 1 && a % plant_every == 0) ++planted_found;
  });
  const double joined = seconds();
  std::size_t planted = 0;
  for (std::size_t first = 0; first + 1 < n; first += plant_every)
    planted += matching_keys(packed.keys(first), packed.keys(first + 1), m) >= threshold * m;
  std::printf(
      "| fingerprints | m | banding (b x r) | making s | join and re-rank s | candidate pairs | "
      "pairs >= %.2f | planted pairs >= %.2f found | recall | peak memory GiB |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n"
      "| %zu | %d | %d x %d | %.1f | %.1f | %zu | %zu | %zu of %zu | %.4f | %.2f |\n",
      threshold, threshold, n, m, bands.bands, bands.rows, made, joined - made, candidates.size(),
      related.load(), planted_found.load(), planted,
      planted ? static_cast<double>(planted_found) / planted : 0.0, peak_gib());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return bench::report_errors("self_join", [&] { return bench_main(argc, argv); });
}
