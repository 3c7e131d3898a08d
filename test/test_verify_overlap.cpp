#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "shapeprint/alignment/verify_overlap.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/fingerprint_shape.h"
#include "shapeprint/pipeline/parameters.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/statistics.h"
#include "test_support.h"
#include "virtual_scan_set.h"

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

TEST(VerifyOverlap, RecoversTheMotionOfAMovedScanAndSeesItLieWhollyOnTheOriginal) {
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

  // The verified overlap: the copy lies wholly on the original, in the same motion; the same
  // whichever order the two are given in, and on every run.
  const SurfaceOverlap s = verified_surface_overlap(a, b);
  EXPECT_GT(s.overlap, 0.9);
  EXPECT_LT(rotation_error_deg(s.a_to_b, motion.matrix()), 1.0);
  EXPECT_LT((s.a_to_b.topRightCorner<3, 1>() - motion.translation()).norm(), 0.01 * diagonal);
  const SurfaceOverlap swapped = verified_surface_overlap(b, a);
  EXPECT_EQ(swapped.overlap, s.overlap);
  EXPECT_TRUE(swapped.a_to_b.isApprox(s.a_to_b.inverse()));
  const SurfaceOverlap repeated = verified_surface_overlap(a, b);
  EXPECT_EQ(repeated.overlap, s.overlap);
  EXPECT_EQ(repeated.a_to_b, s.a_to_b);
  // Without locations there is nothing to verify.
  Fingerprint keys_only = b;
  keys_only.has_locations = false;
  EXPECT_THROW(verified_surface_overlap(a, keys_only), IncompatibleError);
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

namespace {

/// Every pair of a virtual set: its true overlap (the smaller share of either scan within 0.5 %
/// of the diagonal of the other, in the true poses) and its verified overlap.
struct PairScores {
  std::vector<double> overlapping, apart;  ///< verified, of pairs >= 0.3 and < 0.05 true
  double worst_error = 0;                  ///< largest |verified - true| of overlapping pairs
  int overlapping_near_truth = 0;          ///< whose motion is within 5 degrees of the truth
  int high_in_a_wrong_motion = 0;          ///< overlapping, >= 0.3 verified, motion farther off
};

PairScores score_pairs(const fixtures::VirtualSet& set, const SurfaceOverlapOptions& options) {
  const double radius = 0.005 * bounding_box_diagonal(set.mesh);
  std::vector<std::vector<Eigen::Vector3d>> world;
  for (std::size_t i = 0; i < set.scans.size(); ++i)
    world.push_back(transformed(set.scans[i].vertices, set.truth[i].matrix()));
  PairScores out;
  for (std::size_t i = 0; i < world.size(); ++i)
    for (std::size_t j = i + 1; j < world.size(); ++j) {
      const double truth = std::min(fixtures::overlap_fraction(world[i], world[j], radius),
                                    fixtures::overlap_fraction(world[j], world[i], radius));
      const SurfaceOverlap s =
          verified_surface_overlap(set.fingerprints[i], set.fingerprints[j], options);
      if (truth >= 0.3) {
        out.overlapping.push_back(s.overlap);
        out.worst_error = std::max(out.worst_error, std::abs(s.overlap - truth));
        const Eigen::Matrix4d motion = (set.truth[j].inverse() * set.truth[i]).matrix();
        const bool near_truth = rotation_error_deg(s.a_to_b, motion) < 5.0;
        out.overlapping_near_truth += near_truth;
        out.high_in_a_wrong_motion += s.overlap >= 0.3 && !near_truth;
      }
      if (truth < 0.05) out.apart.push_back(s.overlap);
    }
  return out;
}

}  // namespace

TEST(VerifiedSurfaceOverlap, EstimatesTheOverlapOfVirtualScansInTheirTrueMotion) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_162.off");
  const fixtures::VirtualSet set(path);
  const PairScores s = score_pairs(set, {});
  const double auc = roc_auc(s.overlapping, s.apart);
  RecordProperty("auc", std::to_string(auc));
  RecordProperty("worst_error", std::to_string(s.worst_error));
  RecordProperty("near_truth", std::to_string(s.overlapping_near_truth) + " of " +
                                   std::to_string(s.overlapping.size()));
  ASSERT_GE(s.overlapping.size(), 10u);
  ASSERT_GE(s.apart.size(), 5u);
  EXPECT_GE(auc, 0.85);  // issue 29's target for the verified score
  // Most overlapping pairs are found in their true motion (22 of 25 when written, within 2.6
  // degrees; the others score under 0.2), none scores high in another, and the share estimates
  // the true one.
  EXPECT_GE(s.overlapping_near_truth, 0.8 * s.overlapping.size());
  EXPECT_EQ(s.high_in_a_wrong_motion, 0);
  EXPECT_LT(s.worst_error, 0.3);
}

TEST(VerifiedSurfaceOverlap, ATwinRegionOffTheTangentPlanesDoesNotCount) {
  // A human's front and back views fit each other turned about the body's axis; their centres
  // lie near, not on, each other's tangent planes. Counting partners at any height instead
  // raises what the disjoint pairs score and ranks the pairs worse.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/human_001.off");
  const fixtures::VirtualSet set(path);
  SurfaceOverlapOptions loose;
  loose.plane_distance = loose.partner_distance;
  const PairScores tight = score_pairs(set, {}), any_height = score_pairs(set, loose);
  const double auc = roc_auc(tight.overlapping, tight.apart),
               auc_loose = roc_auc(any_height.overlapping, any_height.apart);
  RecordProperty("auc", std::to_string(auc));
  RecordProperty("auc_any_height", std::to_string(auc_loose));
  EXPECT_GT(auc, auc_loose);
  auto mean = [](const std::vector<double>& x) {
    return std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  };
  EXPECT_LT(mean(tight.apart), mean(any_height.apart));
}
