// Comparing two shapes on their surfaces in a given motion (find_duplicates' surface check): a
// noisy, moved copy lies on the original once ICP has refined a rough motion, also when it is
// larger, another shape does not, and the same input gives the same answer.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "shapeprint/alignment/surface_agreement.h"
#include "shapeprint/geometry/normalize.h"
#include "shapeprint/io/read_surface.h"
#include "test_support.h"

using namespace shapeprint;

TEST(SurfaceAgreement, ANoisyMovedCopyLiesOnTheOriginalAndAnotherShapeDoesNot) {
  SHAPEPRINT_REQUIRE_DATA(bunny_path, "bunny/reconstruction/bun_zipper_res2.ply");
  SHAPEPRINT_REQUIRE_DATA(horse_path, "articulated/sumner_horse/horse_ref.obj");
  const Surface bunny = normalized(read_surface(bunny_path), Normalization::Diagonal);
  const Surface horse = normalized(read_surface(horse_path), Normalization::Diagonal);
  const Eigen::Matrix4d motion = fixtures::random_rigid_motion(5, 0.5).matrix();
  // 0.5 % of the diagonal of noise: the copy's vertices are off the surface by about the
  // tolerance of the tangent-plane test.
  const Surface copy = fixtures::with_noise(fixtures::mapped(bunny, motion), 0.005, 7);
  // A rough motion, as matched shingles give one: 5 degrees and 1.5 % of the diagonal off.
  Eigen::Matrix4d rough = Eigen::Matrix4d::Identity();
  rough.topLeftCorner<3, 3>() =
      Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  rough.topRightCorner<3, 1>() = Eigen::Vector3d(0.015, 0, 0);
  rough = motion * rough;

  const OrientedPoints a = area_sample(bunny, 5000, 1.0, 1), b = area_sample(copy, 5000, 1.0, 2);
  ASSERT_EQ(a.points.size(), 5000u);
  const SurfaceAgreement same = surface_agreement(a, b, rough);
  EXPECT_GE(same.share, 0.9);
  const Eigen::Matrix3d turn =
      motion.topLeftCorner<3, 3>().transpose() * same.a_to_b.topLeftCorner<3, 3>();
  EXPECT_LT(fixtures::rotation_degrees(turn), 1.0);
  EXPECT_LT((same.a_to_b.topRightCorner<3, 1>() - motion.topRightCorner<3, 1>()).norm(), 0.005);
  // From the rough motion unrefined the copy agrees less: ICP is what brings it onto the surface.
  SurfaceAgreementOptions no_icp;
  no_icp.icp_iterations = 0;
  EXPECT_LT(surface_agreement(a, b, rough, no_icp).share, same.share - 0.2);

  // Another shape, laid on the bunny as best ICP can from the same start, does not agree.
  const OrientedPoints h = area_sample(horse, 5000, 1.0, 3);
  EXPECT_LT(surface_agreement(h, b, rough).share, 0.5);

  // Normalised by their bounding boxes, a noisy copy and its original differ in size (noise
  // moves the box): the motion is scaled to match the RMS radii before ICP.
  Eigen::Matrix4d larger = motion;
  larger.topLeftCorner<3, 3>() *= 1.05;
  const OrientedPoints c =
      area_sample(fixtures::with_noise(fixtures::mapped(bunny, larger), 0.005, 8), 5000, 1.0, 5);
  const SurfaceAgreement scaled = surface_agreement(a, c, rough);
  EXPECT_GE(scaled.share, 0.9);
  EXPECT_NEAR(std::cbrt(scaled.a_to_b.topLeftCorner<3, 3>().determinant()), 1.05, 0.01);

  // The same input gives the same answer; another seed draws other points.
  const SurfaceAgreement again = surface_agreement(area_sample(bunny, 5000, 1.0, 1), b, rough);
  EXPECT_EQ(again.share, same.share);
  EXPECT_EQ(again.a_to_b, same.a_to_b);
  EXPECT_NE(area_sample(bunny, 5000, 1.0, 4).points, a.points);
}
