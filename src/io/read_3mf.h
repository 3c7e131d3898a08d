// The 3MF reader (3D Manufacturing Format, through Debian's lib3mf): every mesh the build places,
// components resolved and moved by their transforms, as one surface; each build item is a part
// (a print plate of six copies is one shape of six parts).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "shapeprint/io/read_surface.h"

namespace shapeprint {

/// Appends the build's triangles and their vertices (each item's own, in the build's frame) and,
/// per build item, a MeshPart named after its object. Throws InputError naming the file for a
/// file lib3mf cannot read (not a ZIP, no model, malformed XML), an index outside its mesh,
/// or a build without triangles.
void read_3mf(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
              std::vector<Eigen::Vector3i>& triangles, std::vector<MeshPart>& parts);

}  // namespace shapeprint
