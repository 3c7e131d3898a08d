// Stanford .conf scan poses: the bunny's ground truth, and clear errors on bad files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scratch.h"
#include "shapeprint/io/read_scan_poses.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/util/error.h"
#include "test_support.h"

using namespace shapeprint;

TEST(ReadScanPoses, BunnyScansLandOnTheReconstruction) {
  SHAPEPRINT_REQUIRE_DATA(conf, "bunny/scans/bun.conf");
  SHAPEPRINT_REQUIRE_DATA(mesh_path, "bunny/reconstruction/bun_zipper.ply");
  const auto poses = read_scan_poses(conf);
  ASSERT_EQ(poses.size(), 10u);
  EXPECT_EQ(poses[0].file, "bun000.ply");
  EXPECT_TRUE(poses[0].to_world.isApprox(Eigen::Isometry3d::Identity()));
  // With the pose, bun045 lies on the mesh: most points within 1 mm; without it, few do.
  const Surface mesh = read_surface(mesh_path);
  const Surface scan = read_surface(std::filesystem::path(conf).parent_path() / "bun045.ply");
  const Surface posed = transformed(scan, poses[1].to_world.matrix());
  EXPECT_GT(fixtures::overlap_fraction(posed.vertices, mesh.vertices, 0.001), 0.9);
  EXPECT_LT(fixtures::overlap_fraction(scan.vertices, mesh.vertices, 0.001), 0.5);
}

TEST(ReadScanPoses, MalformedAndEmptyFilesAreErrors) {
  const auto dir = fixtures::scratch_dir();
  const auto bad = (dir / "bad.conf").string(), empty = (dir / "empty.conf").string();
  std::ofstream(bad) << "camera 0 0 0 0 0 0 1\nbmesh a.ply 0 0 zero 0 0 0 1\n";
  std::ofstream(empty) << "camera 0 0 0 0 0 0 1\n";
  EXPECT_THROW(read_scan_poses(bad), InputError);
  EXPECT_THROW(read_scan_poses(empty), InputError);
  try {
    read_scan_poses(bad);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_scan_poses((dir / "missing.conf").string()), InputError);
}
