// The STL reader shapeprint uses instead of Open3D's (assimp in Debian's build), which leaks
// memory on malformed files (docs/reliability.md).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace shapeprint {

/// Reads a binary or ASCII STL file: three vertices per facet (in single precision, as the format
/// stores them; shared corners are merged later, by read_surface) and the facet as a triangle. A
/// file is binary when its size is 84 + 50 x the facet count in its header, ASCII when it starts
/// with "solid" otherwise. Throws InputError naming the file (and, in text, the line) for a
/// truncated or malformed file.
void read_stl(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles);

}  // namespace shapeprint
