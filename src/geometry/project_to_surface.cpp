#include "shapeprint/geometry/project_to_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shapeprint {

SurfacePoint project_to_surface(const SurfaceMeasure& measure, const Eigen::Vector3d& p) {
  SurfacePoint out;
  const double h = measure.smoothing_radius;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
  double total = 0, nearest = std::numeric_limits<double>::infinity();
  measure.grid.visit_ball(p, h, [&](int i, double d2) {
    const double k = 1.0 - d2 / (h * h);
    const double w = k * k * measure.weights[i];
    centre += w * measure.points[i];
    normal += w * measure.normals[i];
    total += w;
    if (d2 < nearest || (d2 == nearest && i < out.node)) {
      nearest = d2;
      out.node = i;
    }
  });
  if (!(total > 0) || normal.norm() < 1e-12) {
    out.node = measure.grid.nearest(p);
    out.normal = measure.normals[out.node];
    out.position = p - (p - measure.points[out.node]).dot(out.normal) * out.normal;
    return out;
  }
  centre /= total;
  out.normal = normal.normalized();
  out.position = p - (p - centre).dot(out.normal) * out.normal;
  return out;
}

}  // namespace shapeprint
