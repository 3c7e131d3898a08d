// Projection of points onto the surface a SurfaceMeasure describes.
#pragma once

#include <Eigen/Core>

#include "shapeprint/geometry/surface_measure.h"
#include "shapeprint/geometry/surface_point.h"

namespace shapeprint {

/// Moving-least-squares style projection of `p`: onto the plane through the kernel-weighted
/// area centroid of the quadrature points within the measure's smoothing radius, with their
/// kernel-weighted mean normal. Both vary continuously with `p`, so repeated projection does not
/// amplify rounding (snapping to the nearest point would), and the result does not depend on how
/// the surface was meshed. Far from every point: the tangent plane of the nearest one.
SurfacePoint project_to_surface(const SurfaceMeasure& measure, const Eigen::Vector3d& p);

}  // namespace shapeprint
