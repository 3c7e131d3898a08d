// The OBJ reader shapeprint uses instead of Open3D's, which crashes on malformed faces
// (docs/reliability.md: fuzzing found a file that ends in a segmentation fault).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace shapeprint {

/// Reads the geometry of a Wavefront OBJ file: each `v` line's first three numbers (rounded to
/// single precision, as Open3D's reader stored them, so fingerprints of OBJ files did not
/// change) and each `f` line as a fan of triangles, its corners given as `v`, `v/vt`, `v/vt/vn`
/// or `v//vn` with 1-based or negative (relative) vertex numbers. Other lines (normals, texture
/// coordinates, groups, materials, "#" comments) are skipped. Throws InputError naming the file
/// and line for a malformed vertex or corner, a face with fewer than 3 corners, or a corner that
/// is not one of the vertices read so far.
void read_obj(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles);

}  // namespace shapeprint
