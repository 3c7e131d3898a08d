#include <gtest/gtest.h>

#include <cmath>

#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;

namespace {

double rotation_error_deg(const Eigen::Matrix4d& estimate, const Eigen::Matrix4d& truth) {
  return fixtures::rotation_degrees(truth.topLeftCorner<3, 3>().transpose() *
                                    estimate.topLeftCorner<3, 3>());
}

FingerprintParams scan_params(double diagonal) {
  ParameterRequest r;
  r.delta = 0.011 * diagonal;
  r.rho = 0.075 * diagonal;
  return resolve_parameters(r, diagonal);
}

}  // namespace

TEST(VerifyOverlap, RecoversTheMotionOfAMovedScan) {
  SHAPEPRINT_REQUIRE_DATA(path, "bunny/scans/bun000.ply");
  const Surface scan = read_surface(path);
  const double diagonal = bounding_box_diagonal(scan);
  const FingerprintParams p = scan_params(diagonal);
  const Eigen::Isometry3d motion = fixtures::random_rigid_motion(7, diagonal);
  const Fingerprint a = fingerprint_surface(scan, p);
  const Fingerprint b = fingerprint_surface(transformed(scan, motion.matrix()), p);
  const VerifiedOverlap v = verify_overlap(a, b);
  // Nearly every agreeing component is won by the same shingle moved.
  EXPECT_GT(v.resemblance.resemblance, 0.5);
  EXPECT_GT(v.verified, 0.9 * v.resemblance.resemblance);
  EXPECT_LE(v.verified, v.resemblance.resemblance);
  EXPECT_LT(rotation_error_deg(v.a_to_b, motion.matrix()), 1.0);
  EXPECT_LT((v.a_to_b.topRightCorner<3, 1>() - motion.translation()).norm(), 0.01 * diagonal);
  // The result repeats.
  const VerifiedOverlap again = verify_overlap(a, b);
  EXPECT_EQ(again.verified, v.verified);
  EXPECT_EQ(again.a_to_b, v.a_to_b);
}

TEST(VerifyOverlap, OverlappingBunnyScansVerifyWithTheirTruePoseUnrelatedShapesDoNot) {
  SHAPEPRINT_REQUIRE_DATA(data, "bunny/scans/bun.conf");
  SHAPEPRINT_REQUIRE_DATA(other, "retrieval/shrec07_watertight/teddy_162.off");
  const auto scans = fixtures::bunny_scans(fixtures::data_dir());
  const fixtures::PosedScan* s0 = nullptr;
  const fixtures::PosedScan* s45 = nullptr;
  for (const auto& s : scans) {
    if (s.name == "bun000") s0 = &s;
    if (s.name == "bun045") s45 = &s;
  }
  ASSERT_TRUE(s0 && s45);
  const Surface full = read_surface(fixtures::data_dir() + "/bunny/reconstruction/bun_zipper.ply");
  const double diagonal = bounding_box_diagonal(full);
  const FingerprintParams p = scan_params(diagonal);
  const Fingerprint a = fingerprint_surface(s0->scan, p);
  const Fingerprint b = fingerprint_surface(s45->scan, p);
  const VerifiedOverlap v = verify_overlap(a, b);
  const Eigen::Matrix4d truth = (s45->to_world.inverse() * s0->to_world).matrix();
  EXPECT_GE(v.inliers, 5u);
  EXPECT_LT(rotation_error_deg(v.a_to_b, truth), 5.0);
  EXPECT_LT((v.a_to_b.topRightCorner<3, 1>() - truth.topRightCorner<3, 1>()).norm(),
            0.03 * diagonal);

  // A shape that shares nothing with the scan, scaled to the bunny: agreements are chance ones,
  // and far fewer of them fit one motion.
  Surface teddy = read_surface(other);
  const double scale = diagonal / bounding_box_diagonal(teddy);
  for (auto& x : teddy.vertices) x *= scale;
  const VerifiedOverlap chance = verify_overlap(a, fingerprint_surface(teddy, p));
  EXPECT_LT(chance.verified, 0.5 * v.verified);
}

TEST(VerifyOverlap, TooFewMatchesGiveZeroAndTheIdentity) {
  OverlapHints hints;
  hints.resemblance = {0.002, 2, 1000};
  hints.matches.resize(2);
  VerifyOptions o;
  o.tolerance = 0.01;
  const VerifiedOverlap v = verify_matches(hints, o);
  EXPECT_EQ(v.verified, 0.0);
  EXPECT_EQ(v.a_to_b, Eigen::Matrix4d::Identity());
  o.tolerance = 0;
  EXPECT_THROW(verify_matches(hints, o), std::invalid_argument);
}
