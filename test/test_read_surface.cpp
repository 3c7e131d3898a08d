#include <gtest/gtest.h>
#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/io/PointCloudIO.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <vector>

#include "scratch.h"
#include "shapeprint/io/read_surface.h"
#include "shapeprint/io/write_surface.h"
#include "shapeprint/util/error.h"
#include "shapeprint/util/format.h"
#include "test_support.h"

using namespace shapeprint;
namespace fs = std::filesystem;
using fixtures::expect_input_error;

namespace {

fs::path scratch(const std::string& name) { return fixtures::scratch_dir() / name; }

void write_text(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

}  // namespace

TEST(ReadSurface, BadFilesGetOneLineErrorsNamingFileAndProblem) {
  using namespace std::string_literals;
  struct Case {
    const char* file;
    std::optional<std::string> content;  // nullopt: the file does not exist
    const char* problem;
  };
  const std::string ply_header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\n";
  const std::vector<Case> cases = {
      {"does_not_exist.ply", std::nullopt, "no such file"},
      {"empty.off", "", "empty"},
      {"mesh.abc", "hello", "unsupported format"},
      {"garbage.off", "this is not a mesh\n", "line 1: expected the OFF keyword"},
      {"nan.ply",
       ply_header + "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
       "vertex 1 has a NaN"},
      {"nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", "vertex 1 has a NaN"},
      {"inf.off", "OFF\n3 1 0\n0 0 0\n1 0 inf\n0 1 0\n3 0 1 2\n", "NaN or infinite"},
      // Found by fuzzing: squared distances of such coordinates overflowed into NaN.
      {"huge.xyz", "0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 0 0\n0 2 0\n2 2 0\n3 0 0\n0 3 0\n5e301 3 3\n",
       "vertex 9 has a coordinate beyond ±1e+50 (5e+301); rescale the file"},
      // Found by fuzzing: Open3D's OFF reader crashed on these (docs/reliability.md).
      {"short_face.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 0 1 0\n0 1 0\n0 0 1\n3  1 3\n",
       "line 7: a face needs at least 3 corners"},
      {"few_corners.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n",
       "line 6: face 0 lists fewer corners than its count"},
      {"polygon_range.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 9\n",
       "face 0 refers to a vertex out of range"},
      {"missing_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "file ends after 1 of 2 faces"},
      {"bad_number.off", "OFF\n3 1 0\n0 0 0\n1 0x 0\n0 1 0\n3 0 1 2\n",
       "line 4: expected a coordinate, found '0x'"},
      {"range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "out of range"},
      {"negative.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -1\n", "out of range"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
       "line 4: corner 9 is not one of the 3 vertices read so far"},
      {"relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "corner -4 is not one"},
      {"flat.off", "OFF\n3 1 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n", "degenerate"},
      {"empty.stl", "solid x\nendsolid x\n", "no vertices"},
      {"header_only.ply", ply_header + "end_header\n", "truncated: the file ends in vertex 0 of 3"},
      // Found by fuzzing: Open3D's readers crashed, hung or leaked on these (docs/reliability.md).
      {"polygon_range.ply",
       ply_header + "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           "0 0 0\n1 0 0\n0 1 0\n4 0 1 2 9\n",
       "face 0 refers to a vertex out of range"},
      {"two_corners.ply",
       ply_header + "element face 1\nproperty list uchar int vertex_indices\nend_header\n" +
           "0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
       "face 0 has fewer than 3 corners"},
      {"huge_count.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n",
       "element 'vertex' claims 1000000000 instances, more than the file can hold"},
      {"no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float u\nend_header\n1\n",
       "the vertex element needs scalar x, y and z properties"},
      {"forward.obj", "f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n",
       "line 1: corner 1 is not one of the 0 vertices read so far"},
      {"no_height.pcd",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 10\nHEIGHT\nDATA ascii\n",
       "line 6: HEIGHT needs 1 value(s)"},
      {"points.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 10\nHEIGHT 1\nPOINTS 11\nDATA ascii\n",
       "WIDTH x HEIGHT (10) differs from POINTS (11)"},
      {"short.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nDATA binary\n0123456789",
       "truncated: 10 bytes of data for 2 points of 12 bytes"},
      {"lzf.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA binary_compressed\n"
       "\x04\0\0\0\x0c\0\0\0\xe0\xff\xff\xff"s,
       "the compressed data is corrupt"},
      {"keyword.stl", "solid x\nfacet normal 0 0 1\nouter loop\ntex 1\n",
       "line 4: unknown keyword 'tex'"},
      {"open_facet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
       "truncated: the file ends inside a facet"},
      {"three.xyz", "0 0 0\n1 0 0\n0 1 0\n", "at least 10"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path path = scratch(c.file);
    if (c.content) write_text(path, *c.content);
    expect_input_error(path, c.problem);
  }
}

TEST(ReadSurface, TruncatedRealMesh) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/fourleg_398.off");
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto p = scratch("truncated.off");
  write_text(p, text.substr(0, text.size() / 2));
  expect_input_error(p, "truncated");
}

TEST(ReadSurface, TruncatedBinaryPly) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/fourleg_398.off");
  Surface s = read_surface(path);
  auto full = scratch("full.ply");
  write_surface(s, full.string());  // Open3D writes binary PLY
  std::ifstream in(full, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto p = scratch("truncated.ply");
  std::ofstream(p, std::ios::binary) << bytes.substr(0, bytes.size() * 2 / 3);
  expect_input_error(p, "truncated");
}

TEST(ReadSurface, ReadsEveryMeshFormat) {
  SHAPEPRINT_REQUIRE_DATA(path, "retrieval/shrec07_watertight/fourleg_398.off");
  Surface s = read_surface(path);
  EXPECT_EQ(s.triangles.size(), 2956u);
  for (const char* ext : {".ply", ".obj", ".stl", ".off"}) {
    auto p = scratch(std::string("copy") + ext);
    write_surface(s, p.string());
    Surface back = read_surface(p.string());
    EXPECT_EQ(back.triangles.size(), s.triangles.size()) << ext;
    // STL stores three corners per triangle: the reader merges them back into shared vertices.
    EXPECT_EQ(back.vertices.size(), s.vertices.size()) << ext;
    EXPECT_NEAR(mesh_area(back), mesh_area(s), 1e-4 * mesh_area(s)) << ext;
  }
}

TEST(ReadSurface, OffVariantsGiveTheSameSurfaceAndPolygonsBecomeFans) {
  // A unit square as two triangles; then with counts on the keyword line, comments, blank
  // lines, CRLF, colours and one quad face instead of two triangles.
  write_text(scratch("square.off"), "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
  write_text(scratch("variant.off"),
             "COFF 4 1 0 # counts here\r\n\n# a comment line\n0 0 0 255 0 0 255\n"
             "1.0e0 0 0 0 255 0 255\n1 1 0 0 0 255 255\n0 1 0 9 9 9 9\n4 0 1 2 3 0.5 0.5 0.5\n");
  const Surface a = read_surface(scratch("square.off").string());
  const Surface b = read_surface(scratch("variant.off").string());
  ASSERT_EQ(b.vertices.size(), 4u);
  EXPECT_EQ(b.vertices[1], Eigen::Vector3d(1, 0, 0));
  ASSERT_EQ(b.triangles.size(), 2u);
  EXPECT_EQ(b.triangles[0], a.triangles[0]);
  EXPECT_EQ(b.triangles[1], a.triangles[1]);
  EXPECT_DOUBLE_EQ(mesh_area(b), 1.0);
  // Coordinates go through single precision, as Open3D's reader kept them (read_off.h).
  write_text(scratch("precise.off"),
             "OFF\n3 1 0\n0.964846 0.152634 0.054403\n1 0 0\n0 1 0.1\n3 0 1 2\n");
  EXPECT_EQ(read_surface(scratch("precise.off").string()).vertices[0],
            Eigen::Vector3f(0.964846f, 0.152634f, 0.054403f).cast<double>());
}

TEST(ReadSurface, PlyInEveryEncodingGivesTheSameMesh) {
  // A unit square (a quad face) with an extra property before x and an extra element between the
  // vertices and the faces, in text, little- and big-endian binary with double coordinates.
  const std::vector<Eigen::Vector3d> square{{0, 0, 0}, {1, 0, 0}, {1, 1, 0.25}, {0, 1, 0}};
  auto header = [](const std::string& format, const std::string& coordinate) {
    return "ply\nformat " + format + " 1.0\ncomment made by hand\nelement vertex 4\n" +
           "property uchar tag\nproperty " + coordinate + " x\nproperty " + coordinate +
           " y\nproperty " + coordinate + " z\nelement edge 1\nproperty int a\n" +
           "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  };
  std::string text = header("ascii", "float");
  for (const auto& v : square)
    text += "7 " + shortest(v.x()) + " " + shortest(v.y()) + " " + shortest(v.z()) + "\n";
  text += "5\n4 0 1 2 3\n";
  write_text(scratch("square_ascii.ply"), text);
  for (const bool big : {false, true}) {
    std::string bytes = header(big ? "binary_big_endian" : "binary_little_endian", "double");
    auto put = [&](const void* value, std::size_t size) {
      std::string b(static_cast<const char*>(value), size);
      if (big) std::reverse(b.begin(), b.end());
      bytes += b;
    };
    for (const auto& v : square) {
      bytes += '\x07';
      for (int k = 0; k < 3; ++k) put(&v[k], 8);
    }
    const std::int32_t edge = 5;
    put(&edge, 4);
    bytes += '\x04';
    for (std::uint32_t corner = 0; corner < 4; ++corner) put(&corner, 4);
    std::ofstream(scratch(big ? "square_big.ply" : "square_little.ply"), std::ios::binary) << bytes;
  }
  for (const char* file : {"square_ascii.ply", "square_little.ply", "square_big.ply"}) {
    SCOPED_TRACE(file);
    const Surface s = read_surface(scratch(file).string());
    EXPECT_EQ(s.vertices, square);
    ASSERT_EQ(s.triangles.size(), 2u);  // the quad as a fan
    EXPECT_EQ(s.triangles[0], Eigen::Vector3i(0, 1, 2));
    EXPECT_EQ(s.triangles[1], Eigen::Vector3i(0, 2, 3));
  }
}

TEST(ReadSurface, PcdInEveryEncodingGivesTheSamePoints) {
  // Open3D writes the three encodings (binary_compressed is LZF, column by column).
  open3d::geometry::PointCloud cloud;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      cloud.points_.emplace_back(0.125 * i, 0.0625 * j, 0.03125 * ((i * j) % 7));
  cloud.normals_.assign(cloud.points_.size(), Eigen::Vector3d(0, 0, 1));  // an extra field
  using Option = open3d::io::WritePointCloudOption;
  for (const bool ascii : {true, false})
    for (const bool compressed : {false, true}) {
      if (ascii && compressed) continue;
      SCOPED_TRACE(ascii ? "ascii" : compressed ? "binary_compressed" : "binary");
      Option option;
      option.write_ascii = ascii ? Option::IsAscii::Ascii : Option::IsAscii::Binary;
      option.compressed =
          compressed ? Option::Compressed::Compressed : Option::Compressed::Uncompressed;
      const fs::path p = scratch("grid.pcd");
      ASSERT_TRUE(open3d::io::WritePointCloud(p.string(), cloud, option));
      const Surface s = read_surface(p.string());
      EXPECT_EQ(s.vertices, cloud.points_);
    }
}

TEST(ReadSurface, RangeScanBecomesCloudWithNormalsFacingTheScanner) {
  SHAPEPRINT_REQUIRE_DATA(scan_path, "bunny/scans/bun000.ply");
  SHAPEPRINT_REQUIRE_DATA(mesh_path, "bunny/reconstruction/bun_zipper.ply");
  Surface scan = read_surface(scan_path);
  ASSERT_TRUE(scan.is_point_cloud());
  EXPECT_EQ(scan.vertices.size(), scan.normals.size());
  EXPECT_GT(scan.vertices.size(), 30000u);
  // bun000 is in the frame of the zippered mesh: its normals must agree with the mesh's
  // (outward) vertex normals at the nearest mesh vertex.
  Surface mesh = read_surface(mesh_path);
  const std::vector<Eigen::Vector3d> vertex_normals = as_oriented_cloud(mesh).normals;
  Eigen::MatrixXd pts(3, mesh.vertices.size());
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) pts.col(i) = mesh.vertices[i];
  open3d::geometry::KDTreeFlann tree(pts);
  std::size_t agree = 0, checked = 0;
  std::vector<int> idx;
  std::vector<double> d2;
  for (std::size_t i = 0; i < scan.vertices.size(); i += 10) {
    tree.SearchKNN(scan.vertices[i], 1, idx, d2);
    if (d2[0] > 1e-6) continue;  // farther than 1 mm: not on the reconstruction
    ++checked;
    agree += scan.normals[i].dot(vertex_normals[idx[0]]) > 0;
  }
  ASSERT_GT(checked, 1000u);
  EXPECT_GT(static_cast<double>(agree) / checked, 0.95);
}

namespace {

/// An ASCII PCD of a 30 x 30 grid on the plane z = 0, with the given VIEWPOINT line.
void write_plane_pcd(const fs::path& path, const std::string& viewpoint) {
  std::ofstream out(path);
  out << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      << "WIDTH 900\nHEIGHT 1\nVIEWPOINT " << viewpoint << "\nPOINTS 900\nDATA ascii\n";
  for (int i = 0; i < 30; ++i)
    for (int j = 0; j < 30; ++j) out << i * 0.01 << " " << j * 0.01 << " 0\n";
}

}  // namespace

TEST(ReadSurface, PcdViewpointOrientsNormalsTowardsTheScanner) {
  for (double z : {5.0, -5.0}) {
    auto p = scratch(z > 0 ? "above.pcd" : "below.pcd");
    write_plane_pcd(p, "0.1 0.1 " + std::to_string(z) + " 1 0 0 0");
    Surface cloud = read_surface(p.string());
    ASSERT_EQ(cloud.normals.size(), 900u);
    for (const auto& n : cloud.normals) ASSERT_GT(n.z() * z, 0.99 * std::abs(z)) << "z = " << z;
  }
}

TEST(ReadSurface, ExplicitViewpointAndXyzClouds) {
  auto p = scratch("plane.xyz");
  {
    std::ofstream out(p);
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 30; ++j) out << i * 0.01 << " " << j * 0.01 << " 0\n";
  }
  ReadOptions below;
  below.viewpoint = Eigen::Vector3d(0.1, 0.1, -3.0);
  Surface cloud = read_surface(p.string(), below);
  EXPECT_TRUE(cloud.is_point_cloud());
  EXPECT_EQ(cloud.vertices.size(), 900u);
  for (const auto& n : cloud.normals) ASSERT_LT(n.z(), -0.99);
}

TEST(ReadSurface, EveryBunnyScanGetsNormalsFacingLikeTheMesh) {
  // Single-view scans are oriented along their dominant normal axis; propagation alone flipped
  // about a third of bun090 (normals agreeing with the mesh: 0.69).
  SHAPEPRINT_REQUIRE_DATA(mesh_path, "bunny/reconstruction/bun_zipper.ply");
  const Surface mesh = read_surface(mesh_path);
  const std::vector<Eigen::Vector3d> normals = as_oriented_cloud(mesh).normals;
  for (const auto& s : fixtures::bunny_scans(fixtures::data_dir())) {
    const Surface posed = transformed(s.scan, s.to_world.matrix());
    EXPECT_GT(fixtures::normal_agreement(posed, mesh.vertices, normals), 0.98) << s.name;
  }
}
