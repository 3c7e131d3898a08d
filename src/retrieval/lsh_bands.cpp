#include "shapeprint/retrieval/lsh_bands.h"

#include <cmath>
#include <stdexcept>

#include "shapeprint/util/invariant_random.h"

namespace shapeprint {
namespace {

// Trapezoid rule over [lo, hi] with enough points for curves this smooth.
template <class F>
double integrate(F f, double lo, double hi) {
  constexpr int kSteps = 200;
  const double h = (hi - lo) / kSteps;
  double sum = 0.5 * (f(lo) + f(hi));
  for (int i = 1; i < kSteps; ++i) sum += f(lo + i * h);
  return sum * h;
}

}  // namespace

double lsh_candidate_probability(double s, const LshBands& b) {
  return 1.0 - std::pow(1.0 - std::pow(s, b.rows), b.bands);
}

LshBands choose_lsh_bands(int m, double threshold, double fp_weight, double fn_weight) {
  if (m < 1) throw std::invalid_argument("LSH banding needs m >= 1");
  if (!(threshold > 0 && threshold < 1))
    throw std::invalid_argument("LSH threshold must lie in (0, 1)");
  LshBands best{1, 1};
  double best_error = INFINITY;
  for (int r = 1; r <= m; ++r)
    for (int b = 1; b * r <= m; ++b) {
      const LshBands candidate{b, r};
      const double fp = integrate([&](double s) { return lsh_candidate_probability(s, candidate); },
                                  0.0, threshold);
      const double fn = integrate(
          [&](double s) { return 1.0 - lsh_candidate_probability(s, candidate); }, threshold, 1.0);
      const double error = fp_weight * fp + fn_weight * fn;
      if (error < best_error) best_error = error, best = candidate;
    }
  return best;
}

std::vector<std::uint64_t> band_keys(const std::vector<std::uint64_t>& keys, const LshBands& b) {
  if (keys.size() < static_cast<std::size_t>(b.bands) * b.rows)
    throw std::invalid_argument("fingerprint shorter than its LSH bands");
  std::vector<std::uint64_t> out(b.bands);
  for (int band = 0; band < b.bands; ++band) {
    std::uint64_t h = hash_combine(0x6c7368ULL, static_cast<std::uint64_t>(band));
    for (int row = 0; row < b.rows; ++row)
      h = hash_combine(h, keys[static_cast<std::size_t>(band) * b.rows + row]);
    out[band] = h;
  }
  return out;
}

}  // namespace shapeprint
