// Reads a triangle mesh (PLY, OBJ, OFF, STL) or a point cloud / range scan (PLY without faces,
// PCD, XYZ, XYZN, PTS), validates it, and gives clouds oriented normals. Meshes, PLY and PCD are
// read by shapeprint's own readers (src/io/), XYZ, XYZN and PTS by Open3D's.
#pragma once

#include <optional>
#include <string>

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

}  // namespace shapeprint
