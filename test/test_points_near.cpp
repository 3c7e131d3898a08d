// The ball query (geometry/points_near.h) against a brute-force check on random points.
#include <gtest/gtest.h>

#include <random>

#include "shapeprint/geometry/points_near.h"

using namespace shapeprint;

TEST(PointsNear, FlagsExactlyThePointsWithinTheRadiusOfSomeCentre) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> points(2000), centres(5);
  for (auto& p : points) p = {u(rng), u(rng), u(rng)};
  for (auto& c : centres) c = {u(rng), u(rng), u(rng)};
  const double radius = 0.15;
  const std::vector<bool> near = points_near(points, centres, radius);
  ASSERT_EQ(near.size(), points.size());
  int flagged = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool within = false;
    for (const auto& c : centres) within = within || (points[i] - c).norm() <= radius;
    EXPECT_EQ(near[i], within) << i;
    flagged += within;
  }
  EXPECT_GT(flagged, 50);  // the case is not trivially all-false
  EXPECT_EQ(points_near(points, {}, radius), std::vector<bool>(points.size(), false));
  EXPECT_TRUE(points_near({}, centres, radius).empty());
}
