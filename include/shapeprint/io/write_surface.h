// Writes a mesh or cloud through Open3D (the format chosen by the file's extension), or a mesh
// as 3MF through lib3mf.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// Writes a mesh or cloud in any format Open3D writes (chosen by extension: PLY, OBJ, OFF, STL,
/// glTF / GLB, ...), or a mesh as one 3MF object (.3mf, single precision), with per-vertex RGB
/// colours in [0, 1] when `vertex_colours` is not empty (PLY keeps them). Throws InputError.
void write_surface(const Surface& surface, const std::string& path,
                   const std::vector<Eigen::Vector3d>& vertex_colours = {});

}  // namespace shapeprint
