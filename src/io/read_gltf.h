// The glTF 2.0 reader (.gltf with its buffers, or one binary .glb), through tinygltf: every
// triangle primitive of every mesh the default scene places, moved into the scene's frame, as
// one surface; each placed mesh is a part (a print plate of six copies is one shape of six parts).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "shapeprint/io/read_surface.h"

namespace shapeprint {

/// Appends the file's triangles and their vertices (each part's own, in the scene's frame) and,
/// per placed mesh, a MeshPart. Triangle strips and fans are split into triangles; points and
/// lines are skipped. Images are not decoded. Throws InputError naming the file for a malformed
/// or truncated file, an accessor outside its buffer, an index outside its vertices, compressed
/// or sparse geometry, or a scene without triangles.
void read_gltf(const std::string& path, std::vector<Eigen::Vector3d>& vertices,
               std::vector<Eigen::Vector3i>& triangles, std::vector<MeshPart>& parts);

}  // namespace shapeprint
