// A point on the surface: what sampling returns and shingles are centred on.
#pragma once

#include <Eigen/Core>

namespace shapeprint {

/// A point on the surface with its unit normal and the quadrature point nearest to it.
struct SurfacePoint {
  Eigen::Vector3d position;
  Eigen::Vector3d normal;
  int node = -1;  ///< index into SurfaceMeasure::points
};

}  // namespace shapeprint
