#include "read_off.h"

#include <limits>

#include "text_lines.h"

namespace shapeprint {
namespace {

bool is_off_keyword(std::string_view token) {
  for (std::string_view prefix : {"ST", "C", "N", "4"})
    if (token.starts_with(prefix)) token.remove_prefix(prefix.size());
  return token == "OFF";
}

}  // namespace

void read_off(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles) {
  TextLines lines(path, '#');
  std::vector<std::string_view> t;
  if (!lines.next(t) || !is_off_keyword(t[0])) lines.fail("expected the OFF keyword");
  if (t.size() == 1 && !lines.next(t)) lines.fail("expected the vertex and face counts");
  const std::size_t first = t.size() >= 3 && is_off_keyword(t[0]) ? 1 : 0;
  if (t.size() < first + 2) lines.fail("expected the vertex and face counts");
  const auto nv = lines.number<long long>(t[first], "a vertex count");
  const auto nf = lines.number<long long>(t[first + 1], "a face count");
  // Each vertex and face takes at least one line, so counts beyond the file's size are wrong.
  constexpr long long kLimit = std::numeric_limits<int>::max() / 4;
  if (nv < 0 || nf < 0 || nv > kLimit || nf > kLimit)
    lines.fail("vertex or face count out of range");
  vertices.clear();
  triangles.clear();
  for (long long v = 0; v < nv; ++v) {
    if (!lines.next(t))
      lines.fail("file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
                 " vertices");
    if (t.size() < 3) lines.fail("a vertex needs 3 coordinates");
    // Single precision, as Open3D's reader (which this one replaced) stores them, so that every
    // OFF file keeps the fingerprint it had; OFF files rarely carry more than 7 digits.
    vertices.emplace_back(lines.number<float>(t[0], "a coordinate"),
                          lines.number<float>(t[1], "a coordinate"),
                          lines.number<float>(t[2], "a coordinate"));
  }
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(t))
      lines.fail("file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const auto corners = lines.number<long long>(t[0], "a corner count");
    if (corners < 3) lines.fail("a face needs at least 3 corners");
    if (static_cast<long long>(t.size()) < corners + 1)
      lines.fail("face " + std::to_string(f) + " lists fewer corners than its count");
    auto corner = [&](long long k) {
      const auto index = lines.number<long long>(t[k + 1], "a vertex index");
      if (index < 0 || index >= nv)
        lines.fail("face " + std::to_string(f) + " refers to a vertex out of range");
      return static_cast<int>(index);
    };
    const int a = corner(0);
    for (long long k = 1; k + 1 < corners; ++k) triangles.emplace_back(a, corner(k), corner(k + 1));
  }
}

}  // namespace shapeprint
