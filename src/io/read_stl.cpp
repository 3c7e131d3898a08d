#include "read_stl.h"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "text_lines.h"

namespace shapeprint {
namespace {

constexpr std::size_t kHeaderBytes = 84, kFacetBytes = 50;

void read_binary(const std::string& path, std::size_t facets,
                 std::vector<Eigen::Vector3d>& vertices, std::vector<Eigen::Vector3i>& triangles) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(kHeaderBytes);
  std::vector<char> record(kFacetBytes);
  vertices.reserve(3 * facets);
  triangles.reserve(facets);
  for (std::size_t f = 0; f < facets; ++f) {
    if (!in.read(record.data(), kFacetBytes))
      throw InputError(path, "truncated: the file ends in facet " + std::to_string(f));
    for (int corner = 0; corner < 3; ++corner) {
      float xyz[3];  // after the 12 bytes of the facet normal
      std::memcpy(xyz, record.data() + 12 + 12 * corner, sizeof xyz);
      vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
    }
    const int first = static_cast<int>(vertices.size()) - 3;
    triangles.emplace_back(first, first + 1, first + 2);
  }
}

void read_ascii(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
                std::vector<Eigen::Vector3i>& triangles) {
  TextLines lines(path, '\0');
  std::vector<std::string_view> t;
  int corners = 0;  // of the facet being read
  while (lines.next(t)) {
    if (t[0] == "vertex") {
      if (t.size() < 4) lines.fail("a vertex needs 3 coordinates");
      if (++corners > 3) lines.fail("a facet with more than 3 vertices");
      vertices.emplace_back(lines.number<float>(t[1], "a coordinate"),
                            lines.number<float>(t[2], "a coordinate"),
                            lines.number<float>(t[3], "a coordinate"));
    } else if (t[0] == "endfacet") {
      if (corners != 3) lines.fail("a facet needs 3 vertices");
      const int first = static_cast<int>(vertices.size()) - 3;
      triangles.emplace_back(first, first + 1, first + 2);
      corners = 0;
    } else if (t[0] != "solid" && t[0] != "facet" && t[0] != "outer" && t[0] != "endloop" &&
               t[0] != "endsolid") {
      lines.fail("unknown keyword '" + std::string(t[0].substr(0, 30)) + "'");
    }
  }
  if (corners != 0) throw InputError(path, "truncated: the file ends inside a facet");
}

}  // namespace

void read_stl(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles) {
  vertices.clear();
  triangles.clear();
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  std::ifstream in(path, std::ios::binary);
  char head[kHeaderBytes] = {};
  in.read(head, kHeaderBytes);
  std::uint32_t facets = 0;
  std::memcpy(&facets, head + 80, sizeof facets);
  if (in && size == kHeaderBytes + kFacetBytes * static_cast<std::uintmax_t>(facets))
    return read_binary(path, facets, vertices, triangles);
  if (std::strncmp(head, "solid", 5) == 0) return read_ascii(path, vertices, triangles);
  throw InputError(path, in ? "neither ASCII STL (no 'solid') nor binary STL (size " +
                                  std::to_string(size) + " is not 84 + 50 x " +
                                  std::to_string(facets) + " facets)"
                            : "too short for an STL file");
}

}  // namespace shapeprint
