// applications/compare_matrix.h: the matrix agrees with the pairwise estimates it stands for.
#include <gtest/gtest.h>

#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/applications/compare_matrix.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

std::vector<std::vector<Fingerprint>> bunnies(const std::vector<double>& rhos) {
  std::vector<std::string> paths;
  for (const char* name : {"bun_zipper_res2.ply", "bun_zipper_res3.ply", "bun_zipper_res4.ply"})
    paths.push_back(*fixtures::data_file(std::string("bunny/reconstruction/") + name));
  BatchOptions options;
  options.request.base.m = 300;
  options.rhos = rhos;
  std::vector<std::vector<Fingerprint>> out;
  for (BatchInput& in : fingerprint_shapes(paths, options, ReadOptions{}, false))
    out.push_back(std::move(in.scales));
  return out;
}

}  // namespace

TEST(CompareMatrix, EachEntryIsThePairsEstimateOrVerifiedOverlap) {
  SHAPEPRINT_REQUIRE_DATA(unused, "bunny/reconstruction/bun_zipper_res4.ply");
  const auto fps = bunnies({});
  const auto r = compare_matrix(fps, MatrixScore::Resemblance);
  const auto v = compare_matrix(fps, MatrixScore::Verified);
  ASSERT_EQ(r.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_DOUBLE_EQ(r[i][j], estimate_resemblance(fps[i][0], fps[j][0]).resemblance);
      EXPECT_EQ(v[i][j], i == j ? 1.0 : verified_surface_overlap(fps[i][0], fps[j][0]).overlap);
    }
  EXPECT_GT(r[0][1], r[0][2]);  // res3 is nearer res2 than res4 is
}

TEST(CompareMatrix, SeveralScalesCombineAsCompareDoesAndTheVerifiedScoreRefusesThem) {
  SHAPEPRINT_REQUIRE_DATA(unused, "bunny/reconstruction/bun_zipper_res4.ply");
  const auto fps = bunnies({0.02, 0.04});
  const auto r = compare_matrix(fps, MatrixScore::Resemblance);
  EXPECT_DOUBLE_EQ(r[0][1], estimate_resemblance(fps[0], fps[1]).combined);
  EXPECT_THROW(compare_matrix(fps, MatrixScore::Verified), std::invalid_argument);
  auto mixed = bunnies({});
  mixed.push_back(fps[0]);
  EXPECT_THROW(compare_matrix(mixed, MatrixScore::Resemblance), IncompatibleError);
  EXPECT_EQ(matrix_score_from_string("verified"), MatrixScore::Verified);
  EXPECT_THROW(matrix_score_from_string("best"), std::invalid_argument);
}

TEST(CompareMatrix, ExactComparisonOfAShapeWithItselfIsOne) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/reconstruction/bun_zipper_res4.ply");
  const Surface s = read_surface(path);
  ParameterRequest r;
  const auto scales = resolve_scales(r, {0.02, 0.04}, bounding_box_diagonal(s));
  const ExactComparison same = compare_exactly(s, s, scales);
  ASSERT_EQ(same.per_scale.size(), 2u);
  EXPECT_EQ(same.resemblance, 1.0);
  EXPECT_GT(same.shingles_a, 0u);
  const ExactComparison other = compare_exactly(s, fixtures::with_noise(s, 0.002, 1), scales);
  EXPECT_LT(other.resemblance, 1.0);
  EXPECT_DOUBLE_EQ(other.resemblance, (other.per_scale[0] + other.per_scale[1]) / 2);
}
