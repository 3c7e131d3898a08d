#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "scratch.h"
#include "shapeprint/geometry/surface.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/util/error.h"
#include "test_support.h"

using namespace shapeprint;
namespace fs = std::filesystem;
using fixtures::expect_input_error;
using nlohmann::json;

namespace {

/// A unit tetrahedron's 4 float positions and 12 unsigned short indices, as one glTF buffer.
std::string tetrahedron_buffer() {
  const float positions[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  const std::uint16_t indices[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  std::string bytes(sizeof positions + sizeof indices, '\0');
  std::memcpy(bytes.data(), positions, sizeof positions);
  std::memcpy(bytes.data() + sizeof positions, indices, sizeof indices);
  return bytes;
}

/// A scene of `copies` nodes placing one tetrahedron mesh, 2 apart along x (a print plate).
json plate(int copies) {
  json doc = {{"asset", {{"version", "2.0"}}},
              {"scene", 0},
              {"meshes",
               {{{"name", "tetrahedron"},
                 {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}}}}}}},
              {"buffers", {{{"byteLength", 72}}}},
              {"bufferViews",
               {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 48}},
                {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 24}}}},
              {"accessors",
               {{{"bufferView", 0}, {"componentType", 5126}, {"count", 4}, {"type", "VEC3"}},
                {{"bufferView", 1}, {"componentType", 5123}, {"count", 12}, {"type", "SCALAR"}}}}};
  json scene_nodes = json::array();
  for (int k = 0; k < copies; ++k) {
    doc["nodes"].push_back(
        {{"name", "copy " + std::to_string(k + 1)}, {"mesh", 0}, {"translation", {2.0 * k, 0, 0}}});
    scene_nodes.push_back(k);
  }
  doc["scenes"] = {{{"nodes", scene_nodes}}};
  return doc;
}

/// Writes `doc` as NAME.gltf with its buffer beside it in NAME.bin.
fs::path write_gltf(const std::string& name, json doc, const std::string& buffer) {
  const fs::path dir = fixtures::scratch_dir();
  doc["buffers"][0]["uri"] = name + ".bin";
  std::ofstream(dir / (name + ".bin"), std::ios::binary) << buffer;
  std::ofstream(dir / (name + ".gltf")) << doc.dump();
  return dir / (name + ".gltf");
}

/// Writes `doc` and its buffer as one binary NAME.glb (the JSON and BIN chunks, 4-byte aligned).
fs::path write_glb(const std::string& name, const json& doc, std::string buffer) {
  std::string text = doc.dump();
  text.append((4 - text.size() % 4) % 4, ' ');
  buffer.append((4 - buffer.size() % 4) % 4, '\0');
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  const std::string bytes = "glTF" + u32(2) + u32(12 + 8 + text.size() + 8 + buffer.size()) +
                            u32(text.size()) + "JSON" + text + u32(buffer.size()) +
                            std::string("BIN\0", 4) + buffer;
  const fs::path path = fixtures::scratch_dir() / (name + ".glb");
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

const double kTetrahedronArea = 1.5 + std::sqrt(3.0) / 2;

}  // namespace

TEST(ReadGltf, APlateOfSixCopiesIsOneShapeWhosePartsAreListed) {
  const std::string buffer = tetrahedron_buffer();
  for (const fs::path& path :
       {write_gltf("plate", plate(6), buffer), write_glb("plate", plate(6), buffer)}) {
    SCOPED_TRACE(path.string());
    const MeshArrays arrays = read_mesh_arrays(path.string());
    ASSERT_EQ(arrays.vertices.size(), 24u);
    ASSERT_EQ(arrays.triangles.size(), 24u);
    ASSERT_EQ(arrays.parts.size(), 6u);
    for (int k = 0; k < 6; ++k) {
      const MeshPart& part = arrays.parts[k];
      EXPECT_EQ(part.name, "copy " + std::to_string(k + 1));
      EXPECT_EQ(part.first_triangle, 4u * k);
      EXPECT_EQ(part.triangle_count, 4u);
      // Each copy in the scene's frame: its second corner at (2k + 1, 0, 0).
      const Eigen::Vector3d corner = arrays.vertices[arrays.triangles[part.first_triangle][2]];
      EXPECT_NEAR((corner - Eigen::Vector3d(2.0 * k + 1, 0, 0)).norm(), 0.0, 1e-12);
    }
    const Surface surface = read_surface(path.string());
    EXPECT_NEAR(mesh_area(surface), 6 * kTetrahedronArea, 1e-9);
  }
}

TEST(ReadGltf, NodeTransformsAndStripsAreApplied) {
  // A parent scaled by 25.4 (inches to millimetres) and turned a quarter about z, its child
  // moved along x: the child's corner (1, 0, 0) lands at 25.4 * R (1 + 3, 0, 0) = (0, 101.6, 0).
  json doc = plate(1);
  doc["nodes"] = {{{"scale", {25.4, 25.4, 25.4}},
                   {"rotation", {0, 0, std::sqrt(0.5), std::sqrt(0.5)}},
                   {"children", {1}}},
                  {{"mesh", 0}, {"translation", {3, 0, 0}}}};
  doc["scenes"] = {{{"nodes", {0}}}};
  const MeshArrays arrays =
      read_mesh_arrays(write_gltf("moved", doc, tetrahedron_buffer()).string());
  ASSERT_EQ(arrays.vertices.size(), 4u);
  EXPECT_NEAR((arrays.vertices[1] - Eigen::Vector3d(0, 101.6, 0)).norm(), 0.0, 1e-9);
  EXPECT_EQ(arrays.parts.at(0).name, "tetrahedron");  // an unnamed node takes its mesh's name
  const Surface surface = read_surface(write_glb("moved", doc, tetrahedron_buffer()).string());
  EXPECT_NEAR(mesh_area(surface), 25.4 * 25.4 * kTetrahedronArea, 1e-6);

  // The same four corners as a strip (0 1 2 3): triangles (0 1 2) and (2 1 3).
  json strip = plate(1);
  strip["meshes"][0]["primitives"][0].erase("indices");
  strip["meshes"][0]["primitives"][0]["mode"] = 5;
  const MeshArrays strips =
      read_mesh_arrays(write_gltf("strip", strip, tetrahedron_buffer()).string());
  ASSERT_EQ(strips.triangles.size(), 2u);
  EXPECT_EQ(strips.triangles[0], Eigen::Vector3i(0, 1, 2));
  EXPECT_EQ(strips.triangles[1], Eigen::Vector3i(2, 1, 3));
}

TEST(ReadGltf, BadFilesGetOneLineErrorsNamingFileAndProblem) {
  const std::string buffer = tetrahedron_buffer();
  std::string bad_index = buffer;
  const std::uint16_t seven = 7;
  std::memcpy(bad_index.data() + 48, &seven, 2);
  expect_input_error(write_gltf("bad_index", plate(1), bad_index), "outside the primitive's 4");

  json long_accessor = plate(1);
  long_accessor["accessors"][0]["count"] = 40;
  expect_input_error(write_glb("long_accessor", long_accessor, buffer), "past the end");

  json lines = plate(1);
  lines["meshes"][0]["primitives"][0]["mode"] = 1;
  expect_input_error(write_gltf("lines", lines, buffer), "no triangles");

  json cycle = plate(1);
  cycle["nodes"][0]["children"] = {0};
  expect_input_error(write_gltf("cycle", cycle, buffer), "cycle");

  json sparse = plate(1);
  sparse["accessors"][0]["sparse"] = {{"count", 1},
                                      {"indices", {{"bufferView", 1}, {"componentType", 5123}}},
                                      {"values", {{"bufferView", 0}}}};
  expect_input_error(write_gltf("sparse", sparse, buffer), "sparse");

  const fs::path glb = write_glb("truncated", plate(2), buffer);
  fs::resize_file(glb, fs::file_size(glb) - 30);
  expect_input_error(glb, "glTF");

  const fs::path missing = write_gltf("missing_buffer", plate(1), buffer);
  fs::remove(fixtures::scratch_dir() / "missing_buffer.bin");
  expect_input_error(missing, "glTF");
}

TEST(ReadGltf, InfoListsThePartsOfAPlateAndRefusesATruncatedOneOnOneLine) {
  const fs::path glb = write_glb("plate", plate(6), tetrahedron_buffer());
  const fixtures::CliRun listed = fixtures::run_cli(SHAPEPRINT_CLI, "info --json " + glb.string());
  ASSERT_EQ(listed.status, 0) << listed.err;
  const json summary = json::parse(listed.out);
  EXPECT_EQ(summary["kind"], "mesh");
  EXPECT_EQ(summary["triangles"], 24);
  ASSERT_EQ(summary["parts"].size(), 6u);
  for (const json& part : summary["parts"]) {
    EXPECT_EQ(part["triangles"], 4);
    EXPECT_NEAR(part["area"].get<double>(), kTetrahedronArea, 1e-9);
  }
  EXPECT_NEAR(summary["area"].get<double>(), 6 * kTetrahedronArea, 1e-9);

  fs::resize_file(glb, fs::file_size(glb) / 2);
  const fixtures::CliRun refused = fixtures::run_cli(SHAPEPRINT_CLI, "info " + glb.string());
  EXPECT_EQ(refused.status, 5);  // malformed input
  EXPECT_NE(refused.err.find(glb.string()), std::string::npos) << refused.err;
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
}
