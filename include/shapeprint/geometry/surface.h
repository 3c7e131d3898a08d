// The input shape: a triangle mesh, or a point cloud (range scan) with oriented normals.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace shapeprint {

struct Surface {
  std::string name;                        ///< shown in messages (usually the file path)
  std::vector<Eigen::Vector3d> vertices;   ///< mesh vertices or cloud points, file units
  std::vector<Eigen::Vector3i> triangles;  ///< empty for a point cloud
  std::vector<Eigen::Vector3d> normals;    ///< per-point unit normals (clouds only)
  /// Meshes: for each vertex of the input (the file's or the arrays'), its index in `vertices`,
  /// or -1 when cleaning dropped it (unreferenced, or only in degenerate triangles); duplicates
  /// map to their merged vertex. So per-vertex results can be given in the input's numbering.
  std::vector<int> input_index;
  /// A range scan: a cloud whose normals face one scanner (a viewpoint was known, or the reader
  /// recognised a single view). Commands then default to the scan parameters (make_scan_preset).
  bool single_view = false;
  /// Where the scanner stood, when known (`--viewpoint`, a PCD file's VIEWPOINT).
  std::optional<Eigen::Vector3d> viewpoint;

  bool is_point_cloud() const { return triangles.empty(); }
};

/// Length of the diagonal of the principal-axes (oriented) bounding box: unlike the axis-aligned
/// box, it does not change when the shape is rotated.
double bounding_box_diagonal(const Surface& surface);

/// Total triangle area (meshes only; clouds get theirs from SurfaceMeasure).
double mesh_area(const Surface& surface);

/// The points moved by the rigid motion `motion` (4 x 4, homogeneous): R p + t.
std::vector<Eigen::Vector3d> transformed(std::span<const Eigen::Vector3d> points,
                                         const Eigen::Matrix4d& motion);

/// The directions (normals) turned by the rotation of `motion`: R n.
std::vector<Eigen::Vector3d> rotated(std::span<const Eigen::Vector3d> directions,
                                     const Eigen::Matrix4d& motion);

/// A copy of the surface moved by the rigid motion `motion`: vertices and viewpoint by R p + t,
/// normals by R; triangles and flags unchanged.
Surface transformed(const Surface& surface, const Eigen::Matrix4d& motion);

/// Appends `part`'s points to `into`, and its normals when it has one per point (triangles are
/// not carried over).
void append_points(Surface& into, const Surface& part);

/// The surface as points with outward unit normals: a cloud as it is; a mesh's vertices with
/// area-weighted normals of their triangles (oriented by the file's winding).
Surface as_oriented_cloud(const Surface& surface);

/// At most `max_points` of the vertices, evenly spread through their order (every k-th, from the
/// first): enough for a picture of the shape.
std::vector<Eigen::Vector3d> vertex_sample(const Surface& surface, std::size_t max_points);

}  // namespace shapeprint
