#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "scratch.h"
#include "shapeprint/alignment/free_space.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "test_support.h"
#include "virtual_scanner.h"

using namespace shapeprint;

TEST(VirtualScanner, ScansLieOnTheMeshInTheirPosesAndTogetherCoverIt) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_162.off");
  const Surface mesh = read_surface(path);
  const double diagonal = bounding_box_diagonal(mesh);
  fixtures::VirtualScannerOptions options;
  const auto scans = fixtures::virtual_scans(mesh, options);
  ASSERT_EQ(scans.size(), 10u);
  std::vector<Eigen::Vector3d> all;
  for (const auto& s : scans) {
    ASSERT_GT(s.scan.vertices.size(), 2000u) << s.name;
    EXPECT_TRUE(s.scan.triangles.empty());
    for (const Eigen::Vector3d& p : s.scan.vertices) EXPECT_GT(p.z(), 0) << "behind the scanner";
    const Surface world = transformed(s.scan, s.to_world.matrix());
    // Every scanned point is on the surface (up to noise and the dense sample's spacing) ...
    EXPECT_GT(fixtures::overlap_fraction(world.vertices, mesh.vertices, 0.02 * diagonal), 0.99)
        << s.name;
    // ... and a view sees only part of it.
    const double seen = fixtures::overlap_fraction(mesh.vertices, world.vertices, 0.01 * diagonal);
    EXPECT_GT(seen, 0.15) << s.name;
    EXPECT_LT(seen, 0.7) << s.name;
    all.insert(all.end(), world.vertices.begin(), world.vertices.end());
  }
  // No view from below: the soles and the underside stay unseen (85 % seen when written).
  EXPECT_GT(fixtures::overlap_fraction(mesh.vertices, all, 0.01 * diagonal), 0.8);
  // The same options give the same scans.
  const auto again = fixtures::virtual_scans(mesh, options);
  EXPECT_EQ(again[3].scan.vertices, scans[3].scan.vertices);
}

TEST(VirtualScanner, ReadBackScansGetNormalsFacingTheScanner) {
  SHAPEPRINT_REQUIRE_DATA(path, "articulated/sumner_horse/horse_ref.obj");
  const Surface mesh = read_surface(path);
  const auto dir = fixtures::scratch_dir();
  for (const auto& s : fixtures::virtual_scans(mesh, {})) {
    const std::string file = (dir / (s.name + ".ply")).string();
    write_surface(s.scan, file);
    const Surface cloud = read_surface(file);
    ASSERT_EQ(cloud.normals.size(), cloud.vertices.size());
    std::size_t facing = 0;
    for (std::size_t i = 0; i < cloud.vertices.size(); ++i)
      facing += cloud.normals[i].dot(-cloud.vertices[i]) > 0;
    EXPECT_GT(static_cast<double>(facing) / cloud.vertices.size(), 0.9) << s.name;
  }
  std::filesystem::remove_all(dir);
}

TEST(VirtualScanner, RefusesACloud) {
  Surface cloud;
  cloud.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_THROW(fixtures::virtual_scans(cloud, {}), std::invalid_argument);
}

TEST(FreeSpace, ATruePoseLeavesTheOtherScannersFreeSpaceEmptyAWrongOneDoesNot) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/teddy_162.off");
  const Surface mesh = read_surface(path);
  const double diagonal = bounding_box_diagonal(mesh);
  const auto scans = fixtures::virtual_scans(mesh, {});
  const auto& a = scans[0];
  const auto& b = scans[1];  // 45 degrees apart: they overlap
  const ScannerView view{Eigen::Vector3d::Zero(), 0, b.scan.vertices.size()};
  auto in_b = [&](const Eigen::Isometry3d& a_to_b) {
    std::vector<Eigen::Vector3d> out;
    for (const Eigen::Vector3d& p : a.scan.vertices) out.push_back(a_to_b * p);
    return out;
  };
  const Eigen::Isometry3d truth = b.to_world.inverse() * a.to_world;
  const double tolerance = 0.02 * diagonal;
  EXPECT_LT(free_space_violation(in_b(truth), b.scan, view, tolerance), 0.02);
  // Moved 10 % of the diagonal towards b's scanner: in front of what b saw.
  Eigen::Isometry3d closer = truth;
  closer.pretranslate(Eigen::Vector3d(0, 0, -0.1 * diagonal));
  EXPECT_GT(free_space_violation(in_b(closer), b.scan, view, tolerance), 0.5);
  // Moved as far away from it: behind what b saw, where b knows nothing.
  Eigen::Isometry3d farther = truth;
  farther.pretranslate(Eigen::Vector3d(0, 0, 0.1 * diagonal));
  EXPECT_LT(free_space_violation(in_b(farther), b.scan, view, tolerance), 0.02);
}

namespace {

/// What a scanner at the origin looking along +z saw: a near plane (z = 1) left of the image
/// centre and a far one (z = 2) right of it, one point per pixel of `pixel` radians.
Surface depth_step(double pixel) {
  Surface seen;
  for (int u = -20; u <= 20; ++u)
    for (int v = -20; v <= 20; ++v) {
      const double depth = u < 0 ? 1.0 : 2.0;
      seen.vertices.push_back(depth * Eigen::Vector3d(u * pixel, v * pixel, 1.0));
    }
  return seen;
}

}  // namespace

TEST(FreeSpace, PointsAtADepthEdgeOfTheViewAreNotInItsFreeSpace) {
  const double pixel = 0.01;
  const Surface seen = depth_step(pixel);
  const ScannerView view{Eigen::Vector3d::Zero(), 0, seen.vertices.size()};
  // The near plane continued a fraction of a pixel past its edge, where the nearest ray hit the
  // far plane: the ray beside it saw the near plane there, so nothing says the space was empty.
  std::vector<Eigen::Vector3d> edge;
  for (double u : {0.2, 0.4})
    for (int v = -20; v <= 20; ++v) edge.emplace_back(u * pixel, v * pixel, 1.0);
  EXPECT_LT(free_space_violation(edge, seen, view, 0.05), 0.02);
  // The same points two pixels further right are in front of the far plane on every side.
  for (auto& p : edge) p.x() += 2 * pixel;
  EXPECT_GT(free_space_violation(edge, seen, view, 0.05), 0.98);
}

TEST(FreeSpace, ASurfaceTheScannerWouldSeeEdgeOnSaysNothing) {
  const double pixel = 0.01;
  const Surface seen = depth_step(pixel);
  const ScannerView view{Eigen::Vector3d::Zero(), 0, seen.vertices.size()};
  // A fin in front of the far plane that contains the rays of one pixel column: a scanner gets
  // no return from it, so its absence from the view is no contradiction.
  const double u = 5 * pixel;
  std::vector<Eigen::Vector3d> fin, normals;
  for (double z = 1.2; z < 1.85; z += 0.05)
    for (int v = -20; v <= 20; ++v) {
      fin.push_back(z * Eigen::Vector3d(u, v * pixel, 1.0));
      normals.push_back(Eigen::Vector3d(1.0, 0.0, -u).normalized());
    }
  EXPECT_GT(free_space_violation(fin, seen, view, 0.05), 0.98);  // without normals: in front
  EXPECT_EQ(free_space_violation(fin, seen, view, 0.05, normals), 0.0);
  // Turned to face the scanner, the same points are a contradiction.
  for (auto& n : normals) n = Eigen::Vector3d(0, 0, -1);
  EXPECT_GT(free_space_violation(fin, seen, view, 0.05, normals), 0.98);
}
