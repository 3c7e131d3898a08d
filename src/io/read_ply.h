// The PLY reader shapeprint uses instead of Open3D's, which crashes on malformed polygon faces
// (docs/reliability.md: fuzzing found a file that ends in a segmentation fault).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace shapeprint {

/// Reads a PLY file (ascii, binary_little_endian or binary_big_endian): the x, y, z properties of
/// each `vertex` (any scalar type, kept in double precision as Open3D's reader kept them) and
/// each `face` (its `vertex_indices` or `vertex_index` list) as a fan of triangles; other
/// elements and properties are skipped. `triangles` is empty for a cloud without faces. Throws
/// InputError naming the file (and, in text, the line) for a malformed header, a count or list
/// beyond the file's size, a truncated body, a face with fewer than 3 corners or a corner that is
/// not one of the vertices.
void read_ply(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles);

}  // namespace shapeprint
