#include "shapeprint/geometry/closest_point.h"

#include <limits>
#include <vector>

namespace shapeprint {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Voronoi-region walk over vertices, edges and face (Ericson, Real-Time Collision Detection 5.1.5).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

SurfacePoint project_to_surface(const Surface& surface, const SurfaceMeasure& measure,
                                const Eigen::Vector3d& p, int candidates) {
  std::vector<int> idx;
  std::vector<double> d2;
  SurfacePoint best;
  if (surface.is_point_cloud()) {
    // The cloud's surface near its nearest point q is q's tangent plane: projecting there (not
    // snapping to q) lets samples move by less than the scan spacing.
    measure.tree->SearchKNN(p, 1, idx, d2);
    const Eigen::Vector3d& q = measure.points[idx[0]];
    best.normal = measure.normals[idx[0]];
    best.position = p - (p - q).dot(best.normal) * best.normal;
    best.node = measure.node[idx[0]];
    return best;
  }
  measure.tree->SearchKNN(p, candidates, idx, d2);
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i : idx) {
    const int t = measure.node[i];
    if (t == best.node) continue;
    const auto& tri = surface.triangles[t];
    Eigen::Vector3d q = closest_point_on_triangle(p, surface.vertices[tri[0]],
                                                  surface.vertices[tri[1]], surface.vertices[tri[2]]);
    double dq = (q - p).squaredNorm();
    if (dq < best_d2) {
      best_d2 = dq;
      best.position = q;
      best.node = t;
    }
  }
  best.normal = triangle_normal(surface, best.node);
  return best;
}

}  // namespace shapeprint
