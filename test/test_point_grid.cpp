#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <utility>
#include <vector>

#include "shapeprint/geometry/point_grid.h"

using namespace shapeprint;

namespace {

/// Points of three kinds: spread over a box, a dense clump (runs of cells longer than any chunk
/// the grid works in), and copies of one point; then points exactly on cell walls.
std::vector<Eigen::Vector3d> awkward_points(double cell) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> box(-1.0, 1.0), clump(0.2, 0.2 + 0.3 * cell);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 3000; ++i) points.emplace_back(box(rng), box(rng), 0.3 * box(rng));
  for (int i = 0; i < 500; ++i) points.emplace_back(clump(rng), clump(rng), clump(rng));
  for (int i = 0; i < 40; ++i) points.emplace_back(-0.5, 0.5, 0.1);
  for (int i = -4; i <= 4; ++i) points.emplace_back(i * cell, 0.0, 0.0);
  return points;
}

std::vector<std::pair<int, double>> brute_ball(const std::vector<Eigen::Vector3d>& points,
                                               const Eigen::Vector3d& p, double radius) {
  std::vector<std::pair<int, double>> out;
  for (int i = 0; i < static_cast<int>(points.size()); ++i) {
    const double d2 = (points[i] - p).squaredNorm();
    if (d2 <= radius * radius) out.emplace_back(i, d2);
  }
  return out;
}

}  // namespace

TEST(PointGrid, BallVisitsExactlyThePointsWithinTheRadiusOnceWithTheirDistances) {
  const double cell = 0.1;
  const std::vector<Eigen::Vector3d> points = awkward_points(cell);
  const PointGrid grid(points, cell);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> where(-1.2, 1.2);
  std::vector<Eigen::Vector3d> centres = {
      {0.25, 0.25, 0.25}, {-0.5, 0.5, 0.1}, {0.0, 0.0, 0.0}, {5.0, 5.0, 5.0}};
  for (int i = 0; i < 200; ++i) centres.emplace_back(where(rng), where(rng), where(rng));
  for (const Eigen::Vector3d& p : centres)
    for (double radius : {0.0, 0.03, cell, 0.27, 3.0}) {
      std::vector<std::pair<int, double>> seen;
      grid.visit_ball(p, radius, [&](int i, double d2) { seen.emplace_back(i, d2); });
      std::sort(seen.begin(), seen.end());
      EXPECT_EQ(seen, brute_ball(points, p, radius)) << p.transpose() << " r " << radius;
    }
}

TEST(PointGrid, NearestAndNearestKAgreeWithAFullScanTiesByIndex) {
  const std::vector<Eigen::Vector3d> points = awkward_points(0.1);
  const PointGrid grid(points, 0.1);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> where(-1.5, 1.5);
  std::vector<Eigen::Vector3d> centres = {{-0.5, 0.5, 0.1}, {9.0, -9.0, 0.0}};
  for (int i = 0; i < 100; ++i) centres.emplace_back(where(rng), where(rng), where(rng));
  for (const Eigen::Vector3d& p : centres) {
    std::vector<std::pair<double, int>> all;
    for (int i = 0; i < static_cast<int>(points.size()); ++i)
      all.emplace_back((points[i] - p).squaredNorm(), i);
    std::sort(all.begin(), all.end());
    EXPECT_EQ(grid.nearest(p), all[0].second) << p.transpose();
    for (int k : {1, 8, 60}) {
      std::vector<std::pair<double, int>> found;
      grid.nearest_k(p, k, found);
      const std::vector<std::pair<double, int>> expected(all.begin(), all.begin() + k);
      EXPECT_EQ(found, expected) << p.transpose() << " k " << k;
    }
  }
}

TEST(PointGrid, AnEmptyGridVisitsNothingAndHasNoNearestPoint) {
  const PointGrid grid(std::vector<Eigen::Vector3d>{}, 1.0);
  int visits = 0;
  grid.visit_ball(Eigen::Vector3d::Zero(), 10.0, [&](int, double) { ++visits; });
  EXPECT_EQ(visits, 0);
  EXPECT_EQ(grid.nearest(Eigen::Vector3d::Zero()), -1);
}
