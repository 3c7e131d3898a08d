// Retrieval building blocks: LSH banding, the exhaustive pass, classical MDS, PSB scores.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "shapeprint/retrieval/classical_mds.h"
#include "shapeprint/retrieval/lsh_bands.h"
#include "shapeprint/retrieval/lsh_index.h"
#include "shapeprint/retrieval/packed_fingerprints.h"
#include "shapeprint/retrieval/retrieval_scores.h"

using namespace shapeprint;

TEST(LshBands, ChosenBandingIsSteepAroundTheThreshold) {
  for (double t : {0.2, 0.3, 0.5}) {
    const LshBands b = choose_lsh_bands(1000, t);
    EXPECT_LE(b.bands * b.rows, 1000);
    EXPECT_GT(lsh_candidate_probability(t + 0.1, b), 0.95) << t;
    EXPECT_LT(lsh_candidate_probability(t / 4, b), 0.05) << t;
  }
  EXPECT_THROW(choose_lsh_bands(1000, 1.5), std::invalid_argument);
}

TEST(LshBands, BucketKeysChangeOnlyInTheBandThatChanged) {
  const LshBands b{10, 5};
  std::vector<std::uint64_t> keys(50);
  for (std::size_t i = 0; i < keys.size(); ++i) keys[i] = i * 7919;
  const auto before = band_keys(keys, b);
  keys[23] ^= 1;  // band 4
  const auto after = band_keys(keys, b);
  for (int band = 0; band < 10; ++band) EXPECT_EQ(before[band] == after[band], band != 4) << band;
}

TEST(PackedFingerprints, QueryRanksLikeABruteForceCount) {
  std::mt19937_64 rng(3);
  const int m = 64;
  PackedFingerprints packed(m);
  std::vector<std::uint64_t> query(m);
  for (auto& k : query) k = rng() % 4;  // few values, so many partial agreements and ties
  std::vector<std::vector<std::uint64_t>> rows;
  for (int i = 0; i < 500; ++i) {
    std::vector<std::uint64_t> keys(m);
    for (auto& k : keys) k = rng() % 4;
    rows.push_back(keys);
    packed.add(1000 + i, keys);
  }
  const std::vector<Match> top = packed.query(query, 10, 0.0);
  ASSERT_EQ(top.size(), 10u);
  std::vector<std::pair<int, int>> expected;  // (-matches, index)
  for (int i = 0; i < 500; ++i) {
    int same = 0;
    for (int j = 0; j < m; ++j) same += rows[i][j] == query[j];
    expected.push_back({-same, i});
  }
  std::sort(expected.begin(), expected.end());
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(top[k].id, 1000 + expected[k].second);
    EXPECT_DOUBLE_EQ(top[k].resemblance, -expected[k].first / 64.0);
  }
  EXPECT_TRUE(packed.query(query, 10, 0.99).empty());
}

TEST(ClassicalMds, RecoversAPlanarConfigurationUpToRigidMotion) {
  const std::vector<Eigen::Vector2d> p = {{0, 0}, {3, 0}, {3, 4}, {0, 4}, {1, 2}};
  Eigen::MatrixXd d(5, 5);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) d(i, j) = (p[i] - p[j]).norm();
  const Eigen::MatrixXd xy = classical_mds(d, 2);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j)
      EXPECT_NEAR((xy.row(i) - xy.row(j)).norm(), d(i, j), 1e-9) << i << " " << j;
}

TEST(RetrievalScores, MatchHandComputedValues) {
  // Classes a, a, a, b, b. Query 0 ranks 3, 1, 4, 2: NN miss; first tier (2 results) 1/2; second
  // tier (4) 2/2; DCG = (1/log2(2) + 1/log2(4)) / (1 + 1/log2(2)) = 1.5 / 2.
  const std::vector<std::string> labels = {"a", "a", "a", "b", "b"};
  std::vector<std::vector<double>> s(5, std::vector<double>(5, 0.0));
  auto set = [&](int i, int j, double v) { s[i][j] = s[j][i] = v; };
  set(0, 3, 0.9), set(0, 1, 0.8), set(0, 4, 0.7), set(0, 2, 0.6);
  set(1, 2, 0.95), set(3, 4, 0.95);
  const RetrievalEvaluation e = evaluate_retrieval(s, labels);
  EXPECT_EQ(e.overall.queries, 5u);
  const RetrievalScores& b = e.per_class.at("b");
  EXPECT_DOUBLE_EQ(b.nn, 1.0);  // 3 and 4 find each other first
  EXPECT_DOUBLE_EQ(b.first_tier, 1.0);
  // Query 0 alone, from the class a average: queries 1 and 2 find each other first (NN 1).
  const RetrievalScores& a = e.per_class.at("a");
  EXPECT_NEAR(a.nn, 2.0 / 3.0, 1e-12);
  // Query 1: 2 (0.95), 0 (0.8), then 3 and 4 (0): FT = 2/2. Query 2 likewise. Query 0: 1/2.
  EXPECT_NEAR(a.first_tier, (0.5 + 1 + 1) / 3, 1e-12);
  EXPECT_NEAR(a.second_tier, 1.0, 1e-12);
  EXPECT_NEAR(a.dcg, (0.75 + 1 + 1) / 3, 1e-12);
  // E over 32 results with everything retrieved: P = 2/32, R = 1 for every a query.
  EXPECT_NEAR(a.e_measure, 2 * (2.0 / 32) / (2.0 / 32 + 1), 1e-12);
}

TEST(RetrievalScores, UnlabelledShapesAndSingletonClassesAreNotQueries) {
  const std::vector<std::string> labels = {"a", "a", "", "solo"};
  std::vector<std::vector<double>> s(4, std::vector<double>(4, 0.5));
  s[0][2] = s[1][2] = 0.99;  // the unlabelled shape would win if it took part
  const RetrievalEvaluation e = evaluate_retrieval(s, labels);
  EXPECT_EQ(e.overall.queries, 2u);
  EXPECT_DOUBLE_EQ(e.overall.nn, 1.0);
}

TEST(LshIndex, FindsCloseRowsAndSkipsUnrelatedOnes) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(0, 1);
  const int m = 400;
  std::vector<std::uint64_t> query(m);
  for (auto& k : query) k = rng();
  PackedFingerprints packed(m);
  for (int i = 0; i < 2000; ++i) {
    // Rows 0..99 share 60 % of the query's components, the rest nothing.
    std::vector<std::uint64_t> keys(m);
    for (int j = 0; j < m; ++j) keys[j] = i < 100 && u(rng) < 0.6 ? query[j] : rng();
    packed.add(i, keys);
  }
  const LshIndex index(packed, choose_lsh_bands(m, 0.3));
  const std::vector<std::size_t> candidates = index.candidates(query);
  std::vector<std::size_t> expected(100);
  for (std::size_t i = 0; i < 100; ++i) expected[i] = i;
  EXPECT_EQ(candidates, expected);
}
