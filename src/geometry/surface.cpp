#include "shapeprint/geometry/surface.h"

#include <Eigen/Geometry>

namespace shapeprint {

double bounding_box_diagonal(const Surface& surface) {
  if (surface.vertices.empty()) return 0.0;
  Eigen::Vector3d lo = surface.vertices.front(), hi = lo;
  for (const auto& v : surface.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return (hi - lo).norm();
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
