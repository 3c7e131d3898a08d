#include "shapeprint/geometry/surface.h"

#include <open3d/geometry/BoundingVolume.h>

#include <Eigen/Geometry>

namespace shapeprint {

double bounding_box_diagonal(const Surface& surface) {
  if (surface.vertices.size() < 4) return 0.0;
  return open3d::geometry::OrientedBoundingBox::CreateFromPoints(surface.vertices).extent_.norm();
}

double mesh_area(const Surface& surface) {
  double area = 0.0;
  for (const auto& t : surface.triangles) {
    const auto& a = surface.vertices[t[0]];
    area += 0.5 * (surface.vertices[t[1]] - a).cross(surface.vertices[t[2]] - a).norm();
  }
  return area;
}

}  // namespace shapeprint
