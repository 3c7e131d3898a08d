#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "shapeprint/fingerprint/minhash.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/util/error.h"

using namespace shapeprint;

namespace {

Fingerprint fingerprint_of(const std::vector<std::uint64_t>& hashes, int m, std::uint64_t seed) {
  std::vector<SurfacePoint> samples(hashes.size());
  std::vector<Eigen::Vector3d> normals(hashes.size(), Eigen::Vector3d::UnitZ());
  for (std::size_t i = 0; i < hashes.size(); ++i) samples[i].position = Eigen::Vector3d(i, 0, 0);
  Fingerprint fp;
  fp.params.m = m;
  fp.params.seed = seed;
  fp.entries = min_hash(hashes, samples, normals, MinHashFamily(m, seed));
  return fp;
}

std::vector<Signature> as_signatures(const std::vector<std::uint64_t>& hashes) {
  std::vector<Signature> out;
  for (auto h : hashes) {
    Signature s(8);
    for (int i = 0; i < 8; ++i) s[i] = static_cast<std::uint8_t>(h >> (8 * i));
    out.push_back(s);
  }
  return out;
}

/// Half-width of the Chernoff interval of Section 4 (Equation 5) for m permutations at
/// resemblance r with failure probability eta: |est - r| <= r * sqrt(4 ln(2/eta) / (m r)).
double chernoff_half_width(double r, int m, double eta) {
  return r * std::sqrt(4.0 * std::log(2.0 / eta) / (m * r));
}

}  // namespace

TEST(MinHash, FamilyIsDeterministicAndAPermutationOfSmallUniverse) {
  MinHashFamily f(4, 9), g(4, 9);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(f.rank(j, 12345), g.rank(j, 12345));
  // a x + b mod p is a bijection on [0, p): distinct inputs below p get distinct ranks.
  std::set<std::uint64_t> ranks;
  for (std::uint64_t x = 0; x < 5000; ++x) ranks.insert(f.rank(0, x));
  EXPECT_EQ(ranks.size(), 5000u);
}

TEST(MinHash, RankIsAffineModuloTheMersennePrime) {
  // pi_j(x) = a x + b mod p: consecutive inputs differ by the same a mod p, and inputs that
  // differ by p rank alike, whatever the size of the input.
  const MinHashFamily f(3, 4);
  constexpr std::uint64_t p = MinHashFamily::kPrime;
  for (int j = 0; j < 3; ++j) {
    const auto step = [&](std::uint64_t x) { return (f.rank(j, x + 1) + p - f.rank(j, x)) % p; };
    const std::uint64_t a = step(0);
    for (std::uint64_t x : {std::uint64_t{1}, std::uint64_t{12345}, p - 2, p, 3 * p + 17})
      EXPECT_EQ(step(x), a) << "permutation " << j << " at " << x;
    for (std::uint64_t x : {std::uint64_t{0}, std::uint64_t{99}, p - 1}) {
      EXPECT_EQ(f.rank(j, x + p), f.rank(j, x)) << "permutation " << j << " at " << x;
      EXPECT_LT(f.rank(j, x), p);
    }
    EXPECT_EQ(f.rank(j, ~std::uint64_t{0}), f.rank(j, ~std::uint64_t{0} - 7 * p));
  }
}

TEST(MinHash, EntryIsTheMinimumRankAndCarriesMultiplicity) {
  std::vector<std::uint64_t> hashes{10, 20, 20, 30, 20};
  Fingerprint fp = fingerprint_of(hashes, 50, 1);
  MinHashFamily family(50, 1);
  for (int j = 0; j < 50; ++j) {
    const MinHashEntry& e = fp.entries[j];
    std::uint64_t lowest = std::numeric_limits<std::uint64_t>::max();
    std::size_t winner = 0;
    for (std::size_t i = 0; i < hashes.size(); ++i) {
      int occurrence = 0;
      for (std::size_t k = 0; k <= i; ++k) occurrence += hashes[k] == hashes[i];
      const std::uint64_t rank = family.rank(j, occurrence_key(hashes[i], occurrence));
      if (rank < lowest) lowest = rank, winner = i;
    }
    EXPECT_EQ(e.rank, lowest) << "permutation " << j;
    EXPECT_EQ(e.shingle, winner) << "permutation " << j;
    EXPECT_EQ(e.multiplicity, e.hash == 20 ? 3u : 1u);
    EXPECT_EQ(hashes[e.shingle], e.hash);
  }
}

TEST(MinHash, IdenticalAndDisjointSets) {
  std::vector<std::uint64_t> a, b;
  for (std::uint64_t i = 0; i < 500; ++i) {
    a.push_back(i * 7919);
    b.push_back(1000000 + i);
  }
  EXPECT_DOUBLE_EQ(
      estimate_resemblance(fingerprint_of(a, 200, 3), fingerprint_of(a, 200, 3)).resemblance, 1.0);
  EXPECT_DOUBLE_EQ(
      estimate_resemblance(fingerprint_of(a, 200, 3), fingerprint_of(b, 200, 3)).resemblance, 0.0);
}

TEST(MinHash, EstimateWithinChernoffBoundOfExactMultisetResemblance) {
  std::mt19937_64 rng(17);
  const int m = 1000;
  const double eta = 1e-3;
  double squared_error = 0, variance = 0;
  const int trials = 20;
  for (int trial = 0; trial < trials; ++trial) {
    // Multisets with heavy repeats: shared and private parts, multiplicities 1..20.
    std::vector<std::uint64_t> a, b;
    for (int i = 0; i < 300; ++i) {
      std::uint64_t h = rng();
      int ma = 1 + rng() % 20, mb = 1 + rng() % 20;
      int kind = rng() % 3;  // 0: both, 1: only a, 2: only b
      for (int k = 0; k < ma && kind != 2; ++k) a.push_back(h);
      for (int k = 0; k < mb && kind != 1; ++k) b.push_back(h);
    }
    std::shuffle(a.begin(), a.end(), rng);
    std::shuffle(b.begin(), b.end(), rng);
    const double exact = exact_resemblance(as_signatures(a), as_signatures(b));
    const double est =
        estimate_resemblance(fingerprint_of(a, m, trial), fingerprint_of(b, m, trial)).resemblance;
    EXPECT_NEAR(est, exact, chernoff_half_width(exact, m, eta)) << "trial " << trial;
    EXPECT_NEAR(est, exact, 0.05) << "trial " << trial;  // the accuracy docs/accuracy.md promises
    squared_error += (est - exact) * (est - exact);
    variance += exact * (1 - exact) / m;
  }
  // matches / m is binomial: its mean squared error over the trials is r(1 - r)/m on average. A
  // biased or correlated estimator exceeds that (the bound is the chi-square 0.999 quantile).
  EXPECT_LT(squared_error, 2.25 * variance);
}

TEST(MinHash, ExactResemblanceCountsMultiplicities) {
  // {x, x, y} vs {x, y, y, z}: min sum = 1 + 1 = 2, max sum = 2 + 2 + 1 = 5.
  EXPECT_DOUBLE_EQ(exact_resemblance(as_signatures({1, 1, 2}), as_signatures({1, 2, 2, 3})), 0.4);
}

TEST(MinHash, DifferentParametersAreAnError) {
  Fingerprint a = fingerprint_of({1, 2, 3}, 10, 1), b = fingerprint_of({1, 2, 3}, 10, 2);
  EXPECT_THROW(estimate_resemblance(a, b), IncompatibleError);
}
