#include <gtest/gtest.h>

#include <cmath>

#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/pipeline/parameters.h"
#include "test_support.h"

using namespace shapeprint;
using fixtures::rotation_degrees;

TEST(RegisterPair, FindsTheTrueMotionOfOverlappingScansAndRefusesUnrelatedOnes) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  SHAPEPRINT_REQUIRE_DATA(cup_path, "retrieval/shrec07_watertight/cup_033.off");
  const fixtures::PosedScan a = fixtures::bunny_scan(conf, "bun000"),
                            b = fixtures::bunny_scan(conf, "bun045");
  const std::vector<Surface> pair = {b.scan, a.scan};
  RegistrationOptions options;
  options.voxel_size = default_voxel_size(pair);
  const double diagonal = reference_diagonal(pair);
  const Eigen::Matrix4d truth = (a.to_world.inverse() * b.to_world).matrix();  // b into a's frame
  auto error = [&](const Eigen::Matrix4d& m) {
    return std::make_pair(
        rotation_degrees(truth.topLeftCorner<3, 3>().transpose() * m.topLeftCorner<3, 3>()),
        (truth.topRightCorner<3, 1>() - m.topRightCorner<3, 1>()).norm() / diagonal);
  };

  const PairRegistration found = register_pair(b.scan, a.scan, {}, {}, options);
  ASSERT_TRUE(found.accepted) << "fitness " << found.fitness << ", rmse " << found.rmse;
  EXPECT_FALSE(found.used_guess);
  const auto [rotation, translation] = error(found.source_to_target);
  EXPECT_LT(rotation, 2.0);
  EXPECT_LT(translation, 0.01);

  // From a guess near the truth, ICP alone is accepted and lands on the same motion.
  Eigen::Matrix4d guess = truth;
  guess.topRightCorner<3, 1>() += Eigen::Vector3d(0.002, -0.001, 0.001);
  const PairRegistration refined = register_pair(b.scan, a.scan, {}, {}, options, guess);
  ASSERT_TRUE(refined.accepted);
  EXPECT_TRUE(refined.used_guess);
  EXPECT_LT(error(refined.source_to_target).first, 2.0);
  EXPECT_LT(error(refined.source_to_target).second, 0.01);

  // A cup at the bunny's size shares no surface with the scan: no registration passes.
  Surface cup = normalized(read_surface(cup_path), Normalization::Diagonal);
  for (Eigen::Vector3d& v : cup.vertices) v *= diagonal;
  EXPECT_FALSE(register_pair(as_oriented_cloud(cup), a.scan, {}, {}, options).accepted);
}

namespace {

/// Points of the surface x(theta, z) = radius(theta, z) (cos theta, sin theta, 0) + (0, 0, z)
/// for theta in [first, last] (radians) and z in [0, 1], about 0.01 apart, with outward normals.
template <class Radius>
Surface patch_about_the_z_axis(double first, double last, Radius radius) {
  auto at = [&](double t, double z) {
    return Eigen::Vector3d(radius(t, z) * std::cos(t), radius(t, z) * std::sin(t), z);
  };
  Surface cloud;
  constexpr double step = 0.01, h = 1e-6;
  for (double t = first; t <= last; t += step)
    for (double z = 0; z <= 1; z += step) {
      const Eigen::Vector3d n =
          ((at(t + h, z) - at(t - h, z)).cross(at(t, z + h) - at(t, z - h))).normalized();
      cloud.vertices.push_back(at(t, z));
      cloud.normals.push_back(n);
    }
  return cloud;
}

/// Bumps repeating every 60 degrees about the axis; the sin(3 z) term lets no half turn that
/// swaps the ends fit.
double periodic_bumps(double t, double z) {
  return 1.0 + 0.1 * std::sin(6 * t) * (std::sin(6 * z) + 0.5 * std::sin(3 * z));
}

Eigen::Matrix4d turned_about_the_z_axis(double radians) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = Eigen::AngleAxisd(radians, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return m;
}

}  // namespace

TEST(RegisterPair, TwoPatchesThatCanSlideOnEachOtherAreRefusedAsUndetermined) {
  // Two views of a surface of revolution overlap well in their true pose, and in every pose
  // turned about its axis or moved along it: no test of fit can say which is right.
  RegistrationOptions o;
  o.voxel_size = 0.02;
  const Eigen::Matrix4d same = Eigen::Matrix4d::Identity();
  auto cylinder = [](double, double) { return 1.0; };
  const Surface a = patch_about_the_z_axis(0.0, 1.6, cylinder);
  const Surface b = patch_about_the_z_axis(0.5, 2.1, cylinder);
  const PairRegistration sliding = check_guess(a, b, o, same);
  EXPECT_GT(sliding.fitness, 0.6);
  EXPECT_LT(sliding.stability, 0.1 * o.min_stability);
  EXPECT_FALSE(sliding.accepted);
  RegistrationOptions lax = o;
  lax.min_stability = 0;
  EXPECT_TRUE(check_guess(a, b, lax, same).accepted);
  // Bumps on the same cylinder hold the pose.
  auto bumpy = [](double t, double z) { return 1.0 + 0.1 * std::sin(6 * t) * std::sin(6 * z); };
  const PairRegistration held = check_guess(patch_about_the_z_axis(0.0, 1.6, bumpy),
                                            patch_about_the_z_axis(0.5, 2.1, bumpy), o, same);
  EXPECT_GT(held.stability, 2 * o.min_stability);
  EXPECT_TRUE(held.accepted);
  EXPECT_LT(rotation_degrees(held.source_to_target.topLeftCorner<3, 3>()), 0.5);
}

TEST(RegisterPair, APatchThatFitsInTwoPosesAboutAsWellIsRefusedAsAmbiguous) {
  // Bumps that repeat every 60 degrees about the axis: the patch turned by one period fits the
  // other about as well as in its true pose (a view of a gear, a rotor), so the overlap cannot
  // say which pose is right.
  const Surface a = patch_about_the_z_axis(0.0, 1.6, periodic_bumps);
  const Surface b = patch_about_the_z_axis(0.5, 2.1, periodic_bumps);
  RegistrationOptions o;
  o.voxel_size = 0.02;
  const Eigen::Matrix4d one_period = turned_about_the_z_axis(M_PI / 3);
  // Either pose alone passes every test of fit.
  const PairRegistration shifted = check_guess(a, b, o, one_period);
  const PairRegistration truth = check_guess(a, b, o, Eigen::Matrix4d::Identity());
  ASSERT_TRUE(shifted.accepted) << to_string(shifted.refusal);
  ASSERT_TRUE(truth.accepted);
  EXPECT_GT(shifted.fitness, o.ambiguity_ratio * truth.fitness);
  // From the shifted guess, RANSAC finds another pose that fits about as well: refused.
  const PairRegistration r = register_pair(a, b, {}, {}, o, one_period);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.refusal, Refusal::Ambiguous);
  EXPECT_GT(r.alternative_fitness, o.ambiguity_ratio * r.fitness);
  EXPECT_EQ(pose_confidence(r, o), 0.0);
  // Without the test the better-fitting pose is taken.
  RegistrationOptions trusting = o;
  trusting.ambiguity_ratio = 0;
  EXPECT_TRUE(register_pair(a, b, {}, {}, trusting, one_period).accepted);
}

TEST(RegisterPair, RefusalsNameTheFirstTestThatFailed) {
  auto cylinder = [](double, double) { return 1.0; };
  RegistrationOptions o;
  o.voxel_size = 0.02;
  const Surface a = patch_about_the_z_axis(0.0, 1.6, cylinder);
  const PairRegistration sliding =
      check_guess(a, patch_about_the_z_axis(0.5, 2.1, cylinder), o, Eigen::Matrix4d::Identity());
  EXPECT_EQ(sliding.refusal, Refusal::Unstable);
  EXPECT_STREQ(to_string(sliding.refusal), "unstable");
  Eigen::Matrix4d far = Eigen::Matrix4d::Identity();
  far(0, 3) = 10;  // nothing of the source near the target
  EXPECT_EQ(check_guess(a, a, o, far).refusal, Refusal::LowFitness);
  const PairRegistration same = check_guess(a, a, o, Eigen::Matrix4d::Identity());
  EXPECT_EQ(same.refusal, Refusal::Unstable);  // a cylinder slides even on itself
  o.min_stability = 0;
  const PairRegistration passed = check_guess(a, a, o, Eigen::Matrix4d::Identity());
  EXPECT_EQ(passed.refusal, Refusal::None);
  EXPECT_GT(pose_confidence(passed, o), 0.5);  // the same cloud: every margin is wide
  EXPECT_LE(pose_confidence(passed, o), 1.0);
}

TEST(RegisterPair, AGuessThatFitsLittleLosesToAPoseThatFitsMore) {
  // The periodic patch again, the other one nearer: turned by one period the guess still passes
  // every test but fits only about half the source, below confident_fitness; RANSAC's pose, the
  // true one, fits about 80 %, clearly more, so it is kept (and the pair is not ambiguous).
  const Surface a = patch_about_the_z_axis(0.0, 1.6, periodic_bumps);
  const Surface b = patch_about_the_z_axis(0.3, 1.9, periodic_bumps);
  RegistrationOptions o;
  o.voxel_size = 0.02;
  const Eigen::Matrix4d one_period = turned_about_the_z_axis(M_PI / 3);
  const PairRegistration guess = check_guess(a, b, o, one_period);
  ASSERT_TRUE(guess.accepted) << to_string(guess.refusal);
  ASSERT_LT(guess.fitness, o.confident_fitness);
  const PairRegistration r = register_pair(a, b, {}, {}, o, one_period);
  ASSERT_TRUE(r.accepted) << to_string(r.refusal);
  EXPECT_FALSE(r.used_guess);
  EXPECT_LT(rotation_degrees(r.source_to_target.topLeftCorner<3, 3>()), 1.0);
  EXPECT_GT(r.fitness, guess.fitness / o.ambiguity_ratio);
  EXPECT_NEAR(r.alternative_fitness, guess.fitness, 1e-9);
  // Accepting any guess that passes keeps the turned pose.
  RegistrationOptions any_guess = o;
  any_guess.confident_fitness = 0;
  any_guess.ambiguity_ratio = 0;
  const PairRegistration old = register_pair(a, b, {}, {}, any_guess, one_period);
  EXPECT_TRUE(old.used_guess);
  EXPECT_GT(rotation_degrees(old.source_to_target.topLeftCorner<3, 3>()), 50.0);
}
