// The OFF reader shapeprint uses instead of Open3D's, which crashes on malformed faces
// (docs/reliability.md: fuzzing found a 65-byte file that ends in a segmentation fault).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace shapeprint {

/// Reads an OFF file ("OFF" or its C/N/ST variants, "#" comments, counts on the header line or
/// the next): the first three numbers of each vertex line (rounded to single precision, as
/// Open3D's reader stored them, so fingerprints of OFF files did not change), and each face as a
/// fan of triangles
/// (extra values on a face line, such as a colour, are ignored). Throws InputError naming the
/// file and line for a missing or malformed header, count, coordinate or face, and for a face
/// with fewer than 3 corners or a corner that is not one of the vertices.
void read_off(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles);

}  // namespace shapeprint
