// The surface as a measure: dense area-weighted quadrature points, grouped into graph nodes
// (triangles of a mesh, points of a cloud) whose adjacency tells which parts are connected.
// Spin images integrate over these points, so they do not depend on how the surface is meshed.
#pragma once

#include <open3d/geometry/KDTreeFlann.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

struct SurfaceMeasureOptions {
  /// Target spacing of the quadrature points on a mesh (absolute length, > 0). A triangle is
  /// split into k x k similar sub-triangles, k = max(1, round(sqrt(area) / spacing)), with one
  /// point at each sub-triangle's centroid: a deterministic, stratified rule that is symmetric
  /// in the corners, so it does not depend on vertex order or position in space.
  double spacing = 0.0;
  /// Clouds: neighbours used for the connectivity graph.
  int cloud_neighbours = 8;
  /// Clouds: two points are linked when closer than this times the median neighbour distance.
  double cloud_link_factor = 3.0;
};

struct SurfaceMeasure {
  std::vector<Eigen::Vector3d> points;   ///< quadrature points
  std::vector<Eigen::Vector3d> normals;  ///< unit normal at each point
  std::vector<double> weights;           ///< area represented by each point
  std::vector<int> node;                 ///< graph node of each point

  /// Rigid- and order-invariant description of each node, used to seed its random draws:
  /// `node_keys` hashes the node's distances to its two nearest anchors (nodes where the surface
  /// bulges most within 4 key quanta), quantised to `key_quantum`; `node_phases` in [0, 1) is the
  /// continuous remainder, which tells apart the nodes of a shell. Both depend only on the
  /// surface near the node, so an edit leaves the draws elsewhere unchanged.
  std::vector<std::uint64_t> node_keys;
  std::vector<double> node_phases;
  std::vector<double> node_areas;      ///< area of each node
  std::vector<int> adjacency_offsets;  ///< CSR: neighbours of node i are
  std::vector<int> adjacency;          ///<   adjacency[offsets[i] .. offsets[i+1])

  /// Meshes: area-weighted vertex normals, interpolated across triangles so that the normal of a
  /// projected point varies continuously (a face normal jumps at every edge).
  std::vector<Eigen::Vector3d> vertex_normals;
  /// Clouds: radius of the kernel that smooths positions and normals when projecting.
  double cloud_smoothing_radius = 0.0;

  double area = 0.0;                                   ///< total area
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< area-weighted centroid
  double key_quantum = 0.0;   ///< shell width of the keys (the quadrature spacing)
  Eigen::MatrixXd tree_data;  ///< 3 x N copy of `points`; Open3D's tree only views its data
  std::unique_ptr<open3d::geometry::KDTreeFlann> tree;  ///< over `points`

  int num_nodes() const { return static_cast<int>(node_keys.size()); }
};

/// Builds the measure. For a mesh, nodes are triangles linked across shared edges; for a cloud,
/// nodes are the points, linked to their near neighbours (see options).
SurfaceMeasure build_surface_measure(const Surface& surface, const SurfaceMeasureOptions& options);

/// A uniformly random point of triangle `t`, drawn in a frame fixed by the triangle's own shape
/// (corners ordered by the length of the opposite edge), so the draw survives vertex reordering.
Eigen::Vector3d random_point_in_triangle(const Surface& surface, int t, double u, double v);

/// Unit normal of triangle `t` (right-hand rule on the stored winding).
Eigen::Vector3d triangle_normal(const Surface& surface, int t);

}  // namespace shapeprint
