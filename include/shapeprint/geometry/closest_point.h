// Projection of points onto the surface a SurfaceMeasure describes.
#pragma once

#include <Eigen/Core>

#include "shapeprint/geometry/surface_measure.h"

namespace shapeprint {

/// A point on the surface with its unit normal and the quadrature point nearest to it.
struct SurfacePoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
  int node = -1;  ///< index into SurfaceMeasure::points
};

/// Moving-least-squares style projection of `p`: onto the plane through the kernel-weighted
/// area centroid of the quadrature points within the measure's smoothing radius, with their
/// kernel-weighted mean normal. Both vary continuously with `p`, so repeated projection does not
/// amplify rounding (snapping to the nearest point would), and the result does not depend on how
/// the surface was meshed. Far from every point: the tangent plane of the nearest one.
SurfacePoint project_to_surface(const SurfaceMeasure& measure, const Eigen::Vector3d& p);

}  // namespace shapeprint
