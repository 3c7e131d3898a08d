#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "shapeprint/alignment/align_scans.h"
#include "shapeprint/fingerprint/resemblance.h"
#include "shapeprint/io/read_surface.h"
#include "test_support.h"
#include "virtual_scan_set.h"

using namespace shapeprint;
using fixtures::fine_scanner;
using fixtures::rotation_degrees;
using fixtures::VirtualSet;

TEST(MergeFingerprints, IsTheElementwiseMinimumWithLocationsMoved) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  const FingerprintParams p = fixtures::bunny_scan_params();
  const Fingerprint a = fingerprint_surface(fixtures::bunny_scan(conf, "bun000").scan, p);
  const Fingerprint b = fingerprint_surface(fixtures::bunny_scan(conf, "bun045").scan, p);
  Eigen::Matrix4d shift = Eigen::Matrix4d::Identity();
  shift(0, 3) = 1.0;
  const Fingerprint m = merge_fingerprints(a, b, shift);
  for (std::size_t j = 0; j < m.entries.size(); ++j) {
    const MinHashEntry& x = a.entries[j];
    const MinHashEntry& y = b.entries[j];
    EXPECT_EQ(m.entries[j].rank, std::min(x.rank, y.rank));
    if (y.rank < x.rank) {
      EXPECT_FLOAT_EQ(m.entries[j].centre.x(), y.centre.x() + 1.0f);
    }
  }
  // The union resembles each part at least as much as the parts resemble each other.
  const double ab = estimate_resemblance(a, b).resemblance;
  EXPECT_GE(estimate_resemblance(m, a).resemblance, ab);
  EXPECT_GE(estimate_resemblance(m, b).resemblance, ab);
}

TEST(AlignScans, VirtualScansOfAMeshJoinInTheirTruePosesTheSameWayOnEveryRun) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_162.off");
  const VirtualSet set(path);
  const auto& [mesh, scans, truth, fps, base] = set;
  AlignmentOptions options = base;
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  EXPECT_LE(a.attempts.size(), 13u);  // the default budget: floor(1.5 (n - 1))
  EXPECT_EQ(default_registration_budget(10), 13);
  EXPECT_EQ(default_registration_budget(8), 10);
  // Most registrations start from the fingerprints' verified motion, none needs all pairs.
  EXPECT_GE(std::count_if(a.attempts.begin(), a.attempts.end(),
                          [](const auto& t) { return t.result.used_guess; }),
            5);
  const ScanAlignment again = align_scans(scans, fps, options);
  EXPECT_EQ(again.components, a.components);
  ASSERT_EQ(again.attempts.size(), a.attempts.size());
  for (std::size_t i = 0; i < scans.size(); ++i) EXPECT_EQ(again.to_common[i], a.to_common[i]);

  // The budget is a hard limit.
  options.max_registrations = 3;
  EXPECT_EQ(align_scans(scans, fps, options).attempts.size(), 3u);
}

TEST(AlignScans, AScanThatFitsOneMemberOfAGroupInAWrongPoseIsRefusedByTheOthersScanners) {
  // An ant's views: a flank laid onto the other flank turned 180 degrees fits the one scan it
  // was registered against, but puts points where the group's other scanners saw empty space.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/ant_081.off");
  VirtualSet set(path);
  // Ranked by the consensus alone, the groups try such a pair of single scans (with the guess
  // checks or the verified overlap's ranking, the wrong pose never comes up on this set).
  // Remembered refusals would rule the pair out before it is registered; this test is about the
  // scanners.
  set.options.check_guesses = false;
  set.options.rank_by_verified_overlap = false;
  set.options.remember_refusals = false;
  const ScanAlignment a = set.align();
  // Every pose is right (without the guess checks not every view joins), and a registration of
  // two single scans passed every closeness test and was refused by the free-space test alone.
  EXPECT_LT(set.worst_rotation_degrees(a), 2.0);
  const RegistrationOptions& r = set.options.registration;
  EXPECT_TRUE(std::any_of(a.attempts.begin(), a.attempts.end(), [&](const auto& t) {
    return t.source_scan >= 0 && !t.result.accepted && t.result.fitness >= r.min_fitness &&
           t.result.rmse <= r.max_rmse * r.voxel_size &&
           t.result.normal_agreement >= r.min_normal_agreement &&
           t.result.free_space_violation > r.max_free_space_violation;
  }));
}

TEST(AlignScans, ScansRefusedOnceForAMisfitAreNotJoinedLaterByAHairsBreadth) {
  // A human's fine views: view 0 laid onto the group of views 4 and 9 fits the shape but the
  // surfaces meet too loosely (RMSE 0.529 and 0.524 voxel, over 0.52); a third try, onto view 9
  // alone, passes at 0.516 in a pose 4 % of the diagonal off. Remembering the refusals keeps view
  // 0 apart instead. (Ranked by the verified overlap, that order of joins does not come up.)
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/human_012.off");
  VirtualSet set(path, fine_scanner());
  set.options.rank_by_verified_overlap = false;
  const ScanAlignment trusting = [&] {
    VirtualSet forgetful = set;
    forgetful.options.remember_refusals = false;
    return forgetful.align();
  }();
  EXPECT_GT(set.worst_shift(trusting), 0.02);
  const ScanAlignment a = set.align();
  EXPECT_LT(set.worst_shift(a), 0.005);
  EXPECT_LT(set.worst_rotation_degrees(a), 2.0);
  // View 0 was refused onto a group for a misfit; no later registration lays two groups holding
  // view 0 and a member of that group together again (none is spent on a join that cannot pass).
  const auto misfit = std::find_if(a.attempts.begin(), a.attempts.end(), [](const auto& t) {
    const bool with_zero =
        t.source_scans == std::vector<int>{0} || t.target_scans == std::vector<int>{0};
    return with_zero &&
           (t.result.refusal == Refusal::HighRmse || t.result.refusal == Refusal::FreeSpace);
  });
  ASSERT_NE(misfit, a.attempts.end());
  const std::vector<int>& other =
      misfit->source_scans == std::vector<int>{0} ? misfit->target_scans : misfit->source_scans;
  auto holds = [](const std::vector<int>& g, int s) {
    return std::find(g.begin(), g.end(), s) != g.end();
  };
  for (auto t = misfit + 1; t != a.attempts.end(); ++t)
    for (int s : other)
      EXPECT_FALSE((holds(t->source_scans, 0) && holds(t->target_scans, s)) ||
                   (holds(t->target_scans, 0) && holds(t->source_scans, s)))
          << "attempt " << (t - a.attempts.begin()) << " joins view 0 and view " << s;
}

TEST(AlignScans, ASmallViewIsTriedAgainstTheGroupThatHoldsItByContainment) {
  // A fish's views: view 0 looks at its head and holds far fewer shingles than the group of the
  // other nine. Its resemblance with that group is below min_resemblance (a small set's
  // resemblance with a union shrinks as the union grows), so it was never tried and stayed
  // apart; candidates are now kept by the containment of the smaller side, and it joins the
  // group in its true pose.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/fish_237.off");
  const VirtualSet set(path);
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  // The first registration tried with view 0 is onto the other nine, which it resembles less
  // than min_resemblance; their refusal then put view 0 against each of the nine, one of which
  // joined it.
  const auto with_zero = std::find_if(a.attempts.begin(), a.attempts.end(), [](const auto& t) {
    return t.source_scans == std::vector<int>{0} || t.target_scans == std::vector<int>{0};
  });
  ASSERT_NE(with_zero, a.attempts.end());
  EXPECT_EQ(with_zero->source_scans.size() + with_zero->target_scans.size(), 10u);
  EXPECT_LT(with_zero->resemblance, set.options.min_resemblance);
}

TEST(AlignScans, PairsWhoseVerifiedMotionFitsAfterIcpAreTriedFirst) {
  // A human's front and back resemble each other as much as two neighbouring views do. Ranked
  // by the fingerprints alone (the consensus then, the verified overlap now), budget goes to
  // such pairs, which cannot register, and the ten views end in several groups; tried first,
  // the pairs whose consensus motion passes the acceptance test after ICP join all ten in the
  // true poses.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/human_001.off");
  VirtualSet set(path);
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  EXPECT_LE(a.attempts.size(), 14u);
  EXPECT_GT(a.guess_checks, 0u);

  set.options.check_guesses = false;
  const ScanAlignment unchecked = set.align();
  EXPECT_GT(unchecked.components.size(), 1u);
  EXPECT_EQ(unchecked.guess_checks, 0u);
}

TEST(AlignScans, PairsRankedByTheirVerifiedOverlapJoinAHorseThatTheConsensusLeavesApart) {
  // The horse's fine views: ranked (after the guess checks) by the consensus, the budget went to
  // pairs that do not register and the views ended in several groups; ranked by the verified
  // overlap, which tells overlapping pairs from disjoint ones far better (docs/alignment.md),
  // all ten join in their true poses within the budget.
  SHAPEPRINT_REQUIRE_DATA(path, "articulated/sumner_horse/horse_ref.obj");
  VirtualSet set(path, fine_scanner());
  ASSERT_TRUE(set.options.rank_by_verified_overlap);
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  EXPECT_LE(a.attempts.size(), 13u);
  set.options.rank_by_verified_overlap = false;
  EXPECT_GT(set.align().components.size(), 1u);
}

TEST(AlignScans, EveryScanRegisteredAgainOntoAllTheOthersSitsInItsTruePose) {
  // The registrations that join this ant's views form a tree, and their errors add up along
  // it: without the polish one view ends 0.6 degrees off, which at the scanner's distance moves
  // its position by more than 1 % of the diagonal. Registered once more onto all nine others,
  // every view is within the limits, with the polish or without it.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/ant_092.off");
  VirtualSet set(path);
  const ScanAlignment a = set.align();
  set.expect_joined_in_true_poses(a);
  EXPECT_EQ(a.refinement_registrations, 20u);  // 10 scans, 2 rounds
  EXPECT_GT(a.refined_poses, 15u);

  set.options.registration.polish_width = 0;
  set.expect_joined_in_true_poses(set.align());

  set.options.refinement.rounds = 0;
  const ScanAlignment tree = set.align();
  ASSERT_EQ(tree.components.size(), 1u);
  EXPECT_EQ(tree.refinement_registrations, 0u);
  const double diagonal = bounding_box_diagonal(set.mesh);
  double worst = 0;
  for (std::size_t i = 1; i < set.scans.size(); ++i) {
    const Eigen::Matrix4d want = (set.truth[0].inverse() * set.truth[i]).matrix();
    worst = std::max(
        worst,
        (tree.to_common[i].topRightCorner<3, 1>() - want.topRightCorner<3, 1>()).norm() / diagonal);
  }
  EXPECT_GT(worst, 0.01);
}

TEST(AlignScans, ViewsOfACupThatCouldTurnAboutItsAxisAreNotJoinedInAWrongPose) {
  // Most views of this cup see a surface of revolution, and before the stability test they all
  // joined in one component with views turned up to 176 degrees about the axis: the turned
  // poses fitted better than the true ones. Now such pairs are refused, and what joins is right.
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/cup_036.off");
  const VirtualSet set(path);
  const ScanAlignment a = set.align();
  EXPECT_LT(set.worst_rotation_degrees(a), 2.0);
  const RegistrationOptions& o = set.options.registration;
  const auto slid = std::count_if(a.attempts.begin(), a.attempts.end(), [&](const auto& t) {
    const PairRegistration& r = t.result;
    return r.fitness >= o.min_fitness && r.rmse <= o.max_rmse * o.voxel_size &&
           r.normal_agreement >= o.min_normal_agreement && r.stability < o.min_stability;
  });
  EXPECT_GE(slid, 3);
}

TEST(AlignScans, NoViewOfACupIsJoinedTurnedAboutItsAxis) {
  // Views of this cup that do not see the handle could lie turned about the axis; with the
  // stability, free-space and ambiguity tests none is joined so (before the scanner hid what
  // oblique surfaces cover, view 8 laid onto views 0 and 7 turned 11 degrees was the case
  // the free-space test refused; on the corrected scans it stays apart).
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/cup_033.off");
  const VirtualSet set(path);
  EXPECT_LT(set.worst_rotation_degrees(set.align()), 2.0);
}

TEST(AlignScans, TwoGroupsJoinedAcrossASeamOfLittleOverlapSitInTheirTruePoses) {
  // This cat's views form two groups of four, which meet where they overlap little. Registered
  // by plain least squares, partners where one group's surface ends inside the other's pulled
  // the second group aside (1 degree on the scans before the scanner fix, 0.29 degrees on the
  // corrected ones); the polish gives those partners no weight.
  SHAPEPRINT_REQUIRE_DATA(path, "articulated/tosca/cat0.off");
  VirtualSet set(path);
  ASSERT_GT(set.options.registration.polish_width, 0.0);
  const ScanAlignment polished = set.align();
  set.expect_joined_in_true_poses(polished);
  set.options.registration.polish_width = 0;
  EXPECT_GT(set.worst_rotation_degrees(set.align()), set.worst_rotation_degrees(polished));
}

TEST(AlignScans, APoseThatFitsLessThanAThirdOfTheScanIsRefused) {
  // Two groups of this octopus's views failed to merge, and a pair of their single scans then
  // passed every test with the octopus turned over, its arms on its arms, at a fitness of 0.29.
  // Over the 21 virtual scan sets every pose that passed below 0.3 was wrong, every right one
  // fitted 0.48 or more; on the bunny's 45 scan pairs the right ones fitted 0.354 or more.
  // (On the corrected scans not every view joins; every pose that does is right.)
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/octopus_121.off");
  VirtualSet set(path);
  ASSERT_EQ(set.options.registration.min_fitness, 0.3);
  EXPECT_LT(set.worst_rotation_degrees(set.align()), 2.0);
  set.options.registration.min_fitness = 0.2;
  // Since the alignment remembers refusals, the pose stays out without the fitness limit too
  // (a registration of some of the same scans had fitted the shape and been refused); with
  // neither, it gets in.
  EXPECT_LT(set.worst_rotation_degrees(set.align()), 2.0);
  set.options.remember_refusals = false;
  EXPECT_GT(set.worst_rotation_degrees(set.align()), 90.0);
}
