// Reads a triangle mesh (PLY, OBJ, OFF, STL, glTF 2.0 / GLB, 3MF) or a point cloud / range scan
// (PLY without faces, PCD, XYZ, XYZN, PTS), validates it, and gives clouds oriented normals.
// Meshes, PLY and PCD are read by shapeprint's own readers (src/io/; glTF through tinygltf, 3MF
// through lib3mf), XYZ, XYZN and PTS by Open3D's.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

struct ReadOptions {
  /// Scanner position used to orient cloud normals (normals point towards it). When unset, a PCD
  /// file's VIEWPOINT is used; failing that, normals are propagated consistently over a k-NN graph
  /// and then flipped so that most point away from the cloud's centroid.
  std::optional<Eigen::Vector3d> viewpoint;
  /// Neighbours used for PCA normal estimation and for orientation propagation.
  int normal_neighbours = 16;
};

/// Throws InputError("<path>: <problem>") for a missing, empty, truncated or malformed file, for
/// NaN/infinite coordinates, out-of-range face indices, or a surface without area.
/// Degenerate (zero-area) triangles and unreferenced vertices are dropped.
Surface read_surface(const std::string& path, const ReadOptions& options = {});

/// One object of a file that holds several (a glTF node placing a mesh, a 3MF build item): its
/// triangles are
/// `triangle_count` consecutive ones of MeshArrays::triangles from `first_triangle`.
struct MeshPart {
  std::string name;
  std::size_t first_triangle = 0, triangle_count = 0;
};

/// A mesh file's vertices and triangles exactly as the file has them (no cleaning), for output
/// that must keep the input's numbering; the same errors as read_surface. `parts` lists the
/// objects of a file that has several (glTF, 3MF), else is empty.
struct MeshArrays {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<MeshPart> parts;
};
MeshArrays read_mesh_arrays(const std::string& path);

/// A mesh from arrays (as the Python bindings get them), validated and cleaned as read_surface
/// cleans a file's (Surface::input_index numbers the arrays' vertices); `name` stands for the
/// file in messages and names the fingerprint.
Surface make_mesh(std::vector<Eigen::Vector3d> vertices, std::vector<Eigen::Vector3i> triangles,
                  const std::string& name);

/// A point cloud from its points, with normals estimated and oriented as read_surface gives a
/// scan's (towards `options.viewpoint` when set).
Surface make_cloud(std::vector<Eigen::Vector3d> points, const std::string& name,
                   const ReadOptions& options = {});

}  // namespace shapeprint
