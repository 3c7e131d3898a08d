// b-bit min-hash (Li and König 2010) on real shapes (issue 31): how many low bits of each
// min-hash key a store could keep. The labelled shapes of the shared data (labels.tsv) are
// normalised to a unit diagonal and fingerprinted with a normalised store's defaults (what
// `db init --normalize diagonal` and `db add` store); then, for each b, every pair's
// resemblance is estimated from the b low bits of the m keys alone,
//   r_b = (P_b - 2^-b) / (1 - 2^-b),  P_b = share of components whose b low bits agree,
// (unrelated winners agree by chance with probability 2^-b). Printed per b:
//  - bytes of keys per shape (m b / 8);
//  - the half-width of the estimate's interval at r = 0.3 for eta = 1e-3 (the normal
//    approximation of Li and König's variance P_b (1 - P_b) / (m (1 - 2^-b)^2)) beside the
//    Chernoff allowance of Section 4 at the same r, m and eta;
//  - over the pairs whose full-key estimate is >= 0.3, the largest |r_b - exact| against the
//    exact multiset resemblance (whole signature multisets), and how many pairs lie within the
//    Chernoff allowance of their exact value;
//  - the leave-one-out retrieval scores (nearest neighbour, first tier, DCG) of `evaluate`.
//
//   build/bench/bbit [--seeds N]   (stores of seeds 1 .. N, default 8; both key forms)
#include <tbb/parallel_for.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "labelled_files.h"
#include "report_errors.h"
#include "shapeprint/applications/shape_store.h"
#include "shapeprint/fingerprint/compact_fingerprint.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/retrieval/packed_fingerprints.h"
#include "shapeprint/retrieval/retrieval_scores.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

/// Chernoff bound of Section 4 (Equation 5): |est - r| <= sqrt(4 r ln(2 / eta) / m) with
/// probability >= 1 - eta.
double chernoff_allowance(double r, int m, double eta) {
  return std::sqrt(4.0 * std::max(r, 1.0 / m) * std::log(2.0 / eta) / m);
}

/// The b-bit estimate of two key vectors (b = 64: the plain estimate), of the keys as they are
/// or mixed first.
double bbit_resemblance(const std::vector<std::uint64_t>& a, const std::vector<std::uint64_t>& b,
                        int bits, bool mix) {
  const std::uint64_t mask = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  int agree = 0;
  for (std::size_t j = 0; j < a.size(); ++j)
    agree +=
        mix ? (mixed_key(a[j]) & mask) == (mixed_key(b[j]) & mask) : (a[j] & mask) == (b[j] & mask);
  const double p = static_cast<double>(agree) / static_cast<double>(a.size());
  if (bits >= 64) return p;
  const double chance = std::ldexp(1.0, -bits);
  return (p - chance) / (1.0 - chance);  // may fall below 0 for unrelated shapes
}

constexpr int kBits[] = {1, 2, 4, 8, 16, 32, 64};
constexpr std::size_t kWidths = std::size(kBits);

/// Over the seeds, per b: the sums of the retrieval scores, the largest error against the exact
/// resemblance and the pairs within the Chernoff allowance.
struct Tally {
  double nn[kWidths] = {}, first_tier[kWidths] = {}, dcg[kWidths] = {}, worst[kWidths] = {};
  int within[kWidths] = {};
};

int bench_main(int argc, char** argv) {
  CLI::App app("b-bit min-hash keys on the labelled shapes: estimate error and retrieval");
  int seeds = 8;
  app.add_option("--seeds", seeds, "stores of seeds 1 .. N (db init --seed)")
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  const std::string data = fixtures::data_dir();
  if (data.empty()) return std::fprintf(stderr, "shared data missing (SHAPEPRINT_DATA)\n"), 1;

  std::vector<std::string> paths, labels;
  for (const bench::LabelledFile& f : bench::labelled_files(data + "/labels.tsv"))
    paths.push_back(f.path), labels.push_back(f.label);
  const std::size_t n = paths.size();
  std::vector<Surface> shapes(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    shapes[i] = normalized(read_surface(paths[i]), Normalization::Diagonal);
  });
  const double eta = 1e-3;
  Tally tally[2];  // keys as stored, keys mixed
  std::size_t close_pairs = 0;
  int m = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    StoreRequest request;
    request.normalization = Normalization::Diagonal;
    request.batch.request.base.seed = static_cast<std::uint64_t>(seed);
    const FingerprintParams params = make_store_header(request).params;
    m = static_cast<int>(params.m);
    std::vector<ShapeSignatures> signatures(n);
    std::vector<std::vector<std::uint64_t>> keys(n);
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      signatures[i] = compute_signatures(shapes[i], params);
      keys[i] = min_hash_keys(make_fingerprint(signatures[i], params, ""));
    });
    // Pairs that resemble (full keys) and their exact resemblance.
    std::vector<std::pair<std::size_t, std::size_t>> close;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (bbit_resemblance(keys[i], keys[j], 64, false) >= 0.3) close.push_back({i, j});
    close_pairs += close.size();
    std::vector<double> exact(close.size());
    tbb::parallel_for(std::size_t{0}, close.size(), [&](std::size_t k) {
      exact[k] = exact_resemblance(signatures[close[k].first].signatures,
                                   signatures[close[k].second].signatures);
    });
    for (int mix = 0; mix < 2; ++mix)
      for (std::size_t w = 0; w < kWidths; ++w) {
        Tally& t = tally[mix];
        for (std::size_t k = 0; k < close.size(); ++k) {
          const double err = std::abs(
              bbit_resemblance(keys[close[k].first], keys[close[k].second], kBits[w], mix) -
              exact[k]);
          t.worst[w] = std::max(t.worst[w], err);
          t.within[w] += err <= chernoff_allowance(exact[k], m, eta);
        }
        std::vector<std::vector<double>> similarity(n, std::vector<double>(n, 1.0));
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = i + 1; j < n; ++j)
            similarity[i][j] = similarity[j][i] = bbit_resemblance(keys[i], keys[j], kBits[w], mix);
        const RetrievalScores s = evaluate_retrieval(similarity, labels).overall;
        t.nn[w] += s.nn, t.first_tier[w] += s.first_tier, t.dcg[w] += s.dcg;
      }
  }

  const double z = 3.29;  // two-sided normal quantile for eta = 1e-3
  std::printf("%zu labelled shapes, m = %d, seeds 1-%d; %zu pairs with full-key estimate >= 0.3\n",
              n, m, seeds, close_pairs);
  for (int mix = 0; mix < 2; ++mix) {
    const Tally& t = tally[mix];
    std::printf("\n%s\n\n", mix ? "Keys mixed (SplitMix64) before their low bits are kept"
                                : "The low bits of the keys as stored");
    std::printf(
        "| b | key bytes per shape | half-width at r = 0.3 (eta 1e-3) | Chernoff allowance at "
        "0.3 | max \\|r_b - exact\\| (pairs >= 0.3) | pairs within Chernoff | mean NN | mean first "
        "tier | mean DCG |\n|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t w = 0; w < kWidths; ++w) {
      const double chance = kBits[w] >= 64 ? 0.0 : std::ldexp(1.0, -kBits[w]);
      const double p = chance + (1 - chance) * 0.3;
      std::printf("| %d | %d | %.4f | %.4f | %.4f | %d of %zu | %.3f | %.3f | %.3f |\n", kBits[w],
                  m * kBits[w] / 8, z * std::sqrt(p * (1 - p) / m) / (1 - chance),
                  chernoff_allowance(0.3, m, eta), t.worst[w], t.within[w], close_pairs,
                  t.nn[w] / seeds, t.first_tier[w] / seeds, t.dcg[w] / seeds);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return shapeprint::bench::report_errors(argv[0], [&] { return bench_main(argc, argv); });
}
