#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "scratch.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/util/error.h"

using namespace shapeprint;
namespace fs = std::filesystem;
using fixtures::expect_input_error;

namespace {

/// The hand-written 3MF files of the fuzz corpus: plate_of_three.3mf builds a tetrahedron, the
/// same moved 4 along x, and "pair" (the tetrahedron and a copy 3 up in z) turned a quarter about
/// z and moved 10 along x, transforms written as 3MF writes them (row vectors, translation last).
fs::path corpus(const std::string& name) {
  return fs::path(SHAPEPRINT_SOURCE_DIR) / "test/fuzz/corpus/3mf" / name;
}

}  // namespace

TEST(Read3mf, ABuildOfThreeItemsIsOneShapeWithItsPartsPlacedByTheirTransforms) {
  const MeshArrays arrays = read_mesh_arrays(corpus("plate_of_three.3mf").string());
  ASSERT_EQ(arrays.triangles.size(), 16u);
  ASSERT_EQ(arrays.parts.size(), 3u);
  EXPECT_EQ(arrays.parts[0].name, "tetrahedron #1");
  EXPECT_EQ(arrays.parts[1].name, "tetrahedron #2");
  EXPECT_EQ(arrays.parts[2].name, "pair");
  EXPECT_EQ(arrays.parts[2].first_triangle, 8u);
  EXPECT_EQ(arrays.parts[2].triangle_count, 8u);
  // The tetrahedron's corner (1, 0, 0) in each placement: as is, moved 4 along x, and in the
  // pair turned a quarter about z (x, y) -> (-y, x) and moved 10 along x, its copy 3 higher.
  const auto corner = [&](std::size_t triangle) {
    return arrays.vertices[arrays.triangles[triangle][2]];
  };
  EXPECT_NEAR((corner(0) - Eigen::Vector3d(1, 0, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((corner(4) - Eigen::Vector3d(5, 0, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((corner(8) - Eigen::Vector3d(10, 1, 0)).norm(), 0.0, 1e-6);
  EXPECT_NEAR((corner(12) - Eigen::Vector3d(10, 1, 3)).norm(), 0.0, 1e-6);
  const Surface surface = read_surface(corpus("plate_of_three.3mf").string());
  EXPECT_NEAR(mesh_area(surface), 4 * (1.5 + std::sqrt(3.0) / 2), 1e-6);
}

TEST(Read3mf, BadFilesGetOneLineErrorsNamingFileAndProblem) {
  expect_input_error(corpus("bad_index.3mf"), "3MF");
  const fs::path truncated = fixtures::scratch_dir() / "truncated.3mf";
  fs::copy_file(corpus("plate_of_three.3mf"), truncated);
  fs::resize_file(truncated, fs::file_size(truncated) / 2);
  expect_input_error(truncated, "ZIP");
  const fs::path text = fixtures::scratch_dir() / "text.3mf";
  std::ofstream(text) << "solid not a 3mf file\n";
  expect_input_error(text, "ZIP");
}

TEST(Read3mf, AMeshWrittenAs3mfOrGlbReadsBackTheSame) {
  const Surface plate = read_surface(corpus("plate_of_three.3mf").string());
  for (const std::string extension : {".3mf", ".glb"}) {
    SCOPED_TRACE(extension);
    const fs::path path = fixtures::scratch_dir() / ("plate" + extension);
    write_surface(plate, path.string());
    const Surface back = read_surface(path.string());
    ASSERT_EQ(back.vertices.size(), plate.vertices.size());
    ASSERT_EQ(back.triangles.size(), plate.triangles.size());
    double worst = 0;
    for (std::size_t i = 0; i < plate.vertices.size(); ++i)
      worst = std::max(worst, (back.vertices[i] - plate.vertices[i]).norm());
    EXPECT_LT(worst, 1e-5);  // single precision, as both formats store it
    EXPECT_NEAR(mesh_area(back), mesh_area(plate), 1e-5);
  }
  Surface cloud;
  cloud.vertices = plate.vertices;
  EXPECT_THROW(write_surface(cloud, (fixtures::scratch_dir() / "cloud.3mf").string()), InputError);
}
