// The surface as a measure: area-weighted quadrature points at a fixed spacing, whatever the
// tessellation, grouped into connected patches whose adjacency tells which parts of the surface
// touch. Spin images integrate over these points; shingles walk the patch graph.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "shapeprint/geometry/point_grid.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// How the anchors that seed the sampler's draws are chosen (see SurfaceMeasure::keys).
enum class AnchorRule : std::uint8_t {
  /// Algorithm 3's rule, kept for repulsion (the scan, align and fragments presets): its steps
  /// spread every changed sample over its neighbours whatever the seeds, and alignment's
  /// acceptance tests were chosen with its samples.
  Plain = 0,
  /// Choices that survive a re-save at 6 significant digits: smoothly weighted local centroids,
  /// a margin between competing anchors, draws turned towards the nearest anchor.
  Stable = 1,
};

struct SurfaceMeasureOptions {
  /// Spacing of the quadrature points (absolute length, > 0). A triangle at least half this
  /// wide is split into k x k similar sub-triangles, k = max(1, round(sqrt(area) / spacing)),
  /// with one point at each sub-triangle's centroid; smaller triangles (and cloud points) are
  /// merged, per cell of side `spacing` and connected piece, into one point at their area
  /// centroid. So a finer mesh of the same surface gets about the same points.
  double spacing = 0.0;
  /// Side of the cells that group points into patches (the shingles' connectivity unit), rounded
  /// to a whole number of spacings; <= 0: 6 spacings (rho / 4 at the default spacing rho / 25).
  double patch_size = 0.0;
  /// Clouds: two points are linked when closer than this times the median neighbour distance.
  double cloud_link_factor = 3.0;
  bool operator==(const SurfaceMeasureOptions&) const = default;
};

struct SurfaceMeasure {
  // Quadrature points, grouped by patch: patch p holds points [patch_points[p], patch_points[p+1]).
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector3d> normals;  ///< unit normal at each point
  std::vector<double> weights;           ///< area each point stands for
  std::vector<int> patch;                ///< patch of each point

  /// Rigid- and order-invariant description of each point, used to seed its random draws:
  /// `keys` hashes the point's distances to its two nearest anchors (points where the surface
  /// bulges most within 4 key quanta), quantised to `key_quantum`; `phases` in [0, 1) is a
  /// continuous remainder of both, which tells apart the points of a shell. Both depend only on the
  /// surface near the point, so an edit leaves the draws elsewhere unchanged.
  std::vector<std::uint64_t> keys;
  std::vector<double> phases;
  /// Unit tangent at each point towards its nearest anchor (AnchorRule::Plain: towards its local
  /// centroid): the direction the sampler's draws are measured from, so they turn with the shape
  /// (zero where a fold leaves no normal).
  std::vector<Eigen::Vector3d> tangents;

  // Patches: connected pieces of the surface inside one cell of side `patch_size`, linked when
  // they touch (CSR adjacency), each with a ball that holds all its points.
  std::vector<int> patch_points;
  std::vector<int> patch_offsets;
  std::vector<int> patch_adjacency;
  std::vector<Eigen::Vector3d> patch_centres;
  std::vector<double> patch_radii;

  double area = 0.0;                                   ///< total area
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  ///< area-weighted centroid
  double key_quantum = 0.0;       ///< shell width of the keys (the quadrature spacing)
  double smoothing_radius = 0.0;  ///< kernel radius of the projection onto the surface
  PointGrid grid;                 ///< over `points`, cells of side `smoothing_radius`

  int num_points() const { return static_cast<int>(points.size()); }
  int num_patches() const { return static_cast<int>(patch_radii.size()); }
};

/// Builds the measure. Cells are laid out in the surface's principal-axes frame centred at its
/// area centroid, so a rigid motion of the input does not change them. Mesh pieces are connected
/// through shared vertices; cloud points when closer than the link length (see options).
/// `anchors` picks how the sampler's seeds are chosen; the pipeline takes it from the sampler
/// (anchor_rule() in sampling/sample_surface.h), so a fingerprint does not store it.
SurfaceMeasure build_surface_measure(const Surface& surface, const SurfaceMeasureOptions& options,
                                     AnchorRule anchors = AnchorRule::Stable);

}  // namespace shapeprint
