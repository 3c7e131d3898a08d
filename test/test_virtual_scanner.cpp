#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "shapeprint/io/read_surface.h"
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
    const Surface world = fixtures::transformed(s.scan, s.to_world);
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
  const auto dir =
      std::filesystem::temp_directory_path() / ("shapeprint-vscan-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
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
