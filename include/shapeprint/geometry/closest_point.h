// Projection of points onto the surface described by a Surface and its SurfaceMeasure.
#pragma once

#include <Eigen/Core>

#include "shapeprint/geometry/surface.h"
#include "shapeprint/geometry/surface_measure.h"

namespace shapeprint {

/// A point on the surface with its unit normal and the graph node it lies in.
struct SurfacePoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
  int node = -1;
};

/// Closest point to `p` on the triangle (a, b, c).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Closest surface point to `p`: on a mesh, the nearest point of the triangles owning the
/// `candidates` nearest quadrature points, with the interpolated vertex normal; on a cloud, the
/// projection onto the locally fitted plane (kernel-weighted mean point and normal).
SurfacePoint project_to_surface(const Surface& surface, const SurfaceMeasure& measure,
                                const Eigen::Vector3d& p, int candidates = 8);

}  // namespace shapeprint
