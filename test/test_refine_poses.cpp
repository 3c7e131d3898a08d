#include <gtest/gtest.h>

#include <cmath>

#include "shapeprint/alignment/refine_poses.h"
#include "test_support.h"
#include "virtual_scan_set.h"

using namespace shapeprint;
using fixtures::rotation_degrees;
using fixtures::VirtualSet;

TEST(RefinePoses, PosesPerturbedByAFractionOfADegreeReturnToTheTruth) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_162.off");
  const VirtualSet set(path);
  const std::size_t n = set.scans.size();
  std::vector<Surface> clouds;
  std::vector<Eigen::Matrix4d> start;
  std::vector<int> all;
  const double diagonal = bounding_box_diagonal(set.mesh);
  const Eigen::Vector3d centre =
      set.truth[0].inverse() *
      Eigen::Map<const Eigen::Matrix3Xd>(set.mesh.vertices[0].data(), 3,
                                         static_cast<int>(set.mesh.vertices.size()))
          .rowwise()
          .mean();
  for (std::size_t i = 0; i < n; ++i) {
    clouds.push_back(as_oriented_cloud(set.scans[i]));
    // Every scan but the first turned 0.5 degrees about the object's centre, on an axis of its
    // own, and shifted 0.2 % of the diagonal: the size of the errors a tree of registrations
    // leaves.
    const Eigen::Vector3d axis =
        Eigen::Vector3d(1.0, std::sin(1.0 + i), std::cos(2.0 * i)).normalized();
    const Eigen::Isometry3d truth = set.truth[0].inverse() * set.truth[i];
    Eigen::Isometry3d error = Eigen::Isometry3d::Identity();
    if (i > 0) {
      error = Eigen::Translation3d(centre) * Eigen::AngleAxisd(0.5 * M_PI / 180, axis) *
              Eigen::Translation3d(-centre + 0.002 * diagonal * axis.unitOrthogonal());
    }
    start.push_back((error * truth).matrix());
    all.push_back(static_cast<int>(i));
  }
  auto worst_degrees = [&](const std::vector<Eigen::Matrix4d>& poses) {
    double worst = 0;
    for (std::size_t i = 1; i < n; ++i) {
      const Eigen::Matrix3d want = (set.truth[0].inverse() * set.truth[i]).rotation();
      worst = std::max(worst, rotation_degrees(want.transpose() * poses[i].topLeftCorner<3, 3>()));
    }
    return worst;
  };
  ASSERT_GT(worst_degrees(start), 0.45);
  // Every scan moves at once towards the others, which are off too, so a step overshoots
  // (worst 0.54, 0.26, 0.28, 0.17 degrees after 1-4 rounds); repeated, the steps converge.
  RefinementOptions six;
  six.rounds = 6;
  const RefinedPoses refined = refine_poses(clouds, start, {all}, set.options.registration, six);
  EXPECT_EQ(refined.registrations, 6 * n);
  EXPECT_LT(worst_degrees(refined.to_common), 0.15);
  EXPECT_EQ(refined.to_common[0], Eigen::Matrix4d::Identity());
  // The same input gives the same poses, bit for bit.
  EXPECT_EQ(refine_poses(clouds, start, {all}, set.options.registration, six).to_common,
            refined.to_common);
  // Two scans keep their one registration.
  EXPECT_EQ(refine_poses(clouds, start, {{0, 1}}, set.options.registration).to_common, start);
}
