#include "read_obj.h"

#include "text_lines.h"

namespace shapeprint {

void read_obj(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles) {
  TextLines lines(path, '#');
  vertices.clear();
  triangles.clear();
  std::vector<std::string_view> t;
  std::vector<int> corners;
  while (lines.next(t)) {
    if (t[0] == "v") {
      if (t.size() < 4) lines.fail("a vertex needs 3 coordinates");
      // Parsed as a double and rounded, as tinyobjloader (Open3D's reader) does.
      auto coordinate = [&](std::string_view token) {
        return static_cast<double>(static_cast<float>(lines.number<double>(token, "a coordinate")));
      };
      vertices.emplace_back(coordinate(t[1]), coordinate(t[2]), coordinate(t[3]));
    } else if (t[0] == "f") {
      if (t.size() < 4) lines.fail("a face needs at least 3 corners");
      corners.clear();
      for (std::size_t k = 1; k < t.size(); ++k) {
        const auto index =
            lines.number<long long>(t[k].substr(0, t[k].find('/')), "a vertex number");
        const long long n = static_cast<long long>(vertices.size());
        const long long v = index > 0 ? index - 1 : n + index;
        if (index == 0 || v < 0 || v >= n)
          lines.fail("corner " + std::to_string(index) + " is not one of the " + std::to_string(n) +
                     " vertices read so far");
        corners.push_back(static_cast<int>(v));
      }
      for (std::size_t m = 1; m + 1 < corners.size(); ++m)
        triangles.emplace_back(corners[0], corners[m], corners[m + 1]);
    }
  }
}

}  // namespace shapeprint
