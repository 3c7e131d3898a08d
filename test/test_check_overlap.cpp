// applications/check_overlap.h: the overlap check of two scans, with and without the shapes.
#include <gtest/gtest.h>

#include "shapeprint/applications/check_overlap.h"
#include "shapeprint/applications/fingerprint_batch.h"
#include "test_support.h"

using namespace shapeprint;

TEST(CheckOverlap, TwoNeighbouringScansVerifyAMotionThatIcpAccepts) {
  SHAPEPRINT_REQUIRE_DATA(a, "bunny/scans/bun000.ply");
  SHAPEPRINT_REQUIRE_DATA(b, "bunny/scans/bun045.ply");
  std::vector<BatchInput> in = fingerprint_shapes({a, b}, BatchOptions{}, ReadOptions{}, false);
  const Fingerprint& fa = in[0].scales.at(0);
  const Fingerprint& fb = in[1].scales.at(0);
  OverlapCheckOptions options;
  options.regions = true;
  const OverlapCheck with = check_overlap(fa, fb, &*in[0].surface, &*in[1].surface, options);
  // The default tolerance is 2 delta, as verify_overlap's.
  const VerifiedOverlap plain = verify_overlap(fa, fb);
  EXPECT_EQ(with.verified.verified, plain.verified);
  EXPECT_TRUE(with.verified.a_to_b.isApprox(plain.a_to_b));
  ASSERT_TRUE(with.checked);
  EXPECT_TRUE(with.checked->accepted);
  EXPECT_EQ(checked_fitness(with), with.checked->fitness);
  ASSERT_TRUE(with.region_a && with.region_b);
  EXPECT_EQ(with.region_a->consistent.size(), in[0].surface->vertices.size());
  EXPECT_GT(with.region_a->share, 0.0);
  EXPECT_LT(with.region_a->share, 1.0);
  for (std::size_t i = 0; i < with.region_b->consistent.size(); ++i) {
    if (with.region_b->consistent[i]) {
      ASSERT_TRUE(with.region_b->matched[i]);
    }
  }
  EXPECT_LE(with.consistent.size(), with.hints.matches.size());

  const OverlapCheck without = check_overlap(fa, fb, nullptr, nullptr);
  EXPECT_FALSE(without.checked);
  EXPECT_FALSE(without.region_a);
  EXPECT_EQ(checked_fitness(without), 0.0);
  EXPECT_EQ(without.verified.verified, with.verified.verified);
}
