#include "shapeprint/geometry/closest_point.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace shapeprint {

Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Voronoi-region walk over vertices, edges and face (Ericson, Real-Time Collision
  // Detection 5.1.5).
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

namespace {

/// Barycentric coordinates of `q` (a point of the triangle) with respect to a, b, c.
Eigen::Vector3d barycentric(const Eigen::Vector3d& q, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d v0 = b - a, v1 = c - a, v2 = q - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1);
  const double d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double denom = d00 * d11 - d01 * d01;
  if (!(denom > 0)) return Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3);
  const double v = (d11 * d20 - d01 * d21) / denom, w = (d00 * d21 - d01 * d20) / denom;
  return Eigen::Vector3d(1.0 - v - w, v, w);
}

/// Moving-least-squares style projection onto a cloud: the plane through the kernel-weighted
/// mean of the nearby points with their kernel-weighted mean normal. Both vary continuously with
/// `p`, so relaxation does not amplify rounding (snapping to the nearest point would).
SurfacePoint project_to_cloud(const SurfaceMeasure& measure, const Eigen::Vector3d& p) {
  std::vector<int> idx;
  std::vector<double> d2;
  SurfacePoint out;
  const double h = measure.cloud_smoothing_radius;
  measure.tree->SearchRadius(p, h, idx, d2);
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::Zero();
  double total = 0, nearest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const double w = std::pow(std::max(0.0, 1.0 - d2[k] / (h * h)), 2);
    centre += w * measure.points[idx[k]];
    normal += w * measure.normals[idx[k]];
    total += w;
    if (d2[k] < nearest) {
      nearest = d2[k];
      out.node = measure.node[idx[k]];
    }
  }
  if (!(total > 0) || normal.norm() < 1e-12) {  // nothing near: fall back to the nearest point
    measure.tree->SearchKNN(p, 1, idx, d2);
    out.node = measure.node[idx[0]];
    out.normal = measure.normals[idx[0]];
    out.position = p - (p - measure.points[idx[0]]).dot(out.normal) * out.normal;
    return out;
  }
  centre /= total;
  out.normal = normal.normalized();
  out.position = p - (p - centre).dot(out.normal) * out.normal;
  return out;
}

}  // namespace

SurfacePoint project_to_surface(const Surface& surface, const SurfaceMeasure& measure,
                                const Eigen::Vector3d& p, int candidates) {
  if (surface.is_point_cloud()) return project_to_cloud(measure, p);
  std::vector<int> idx;
  std::vector<double> d2;
  SurfacePoint best;
  measure.tree->SearchKNN(p, candidates, idx, d2);
  double best_d2 = std::numeric_limits<double>::infinity();
  for (int i : idx) {
    const int t = measure.node[i];
    if (t == best.node) continue;
    const auto& tri = surface.triangles[t];
    Eigen::Vector3d q = closest_point_on_triangle(
        p, surface.vertices[tri[0]], surface.vertices[tri[1]], surface.vertices[tri[2]]);
    double dq = (q - p).squaredNorm();
    if (dq < best_d2) {
      best_d2 = dq;
      best.position = q;
      best.node = t;
    }
  }
  // Phong-interpolated normal: continuous across edges, unlike the face normal.
  const auto& tri = surface.triangles[best.node];
  const Eigen::Vector3d w = barycentric(best.position, surface.vertices[tri[0]],
                                        surface.vertices[tri[1]], surface.vertices[tri[2]]);
  const Eigen::Vector3d n = w[0] * measure.vertex_normals[tri[0]] +
                            w[1] * measure.vertex_normals[tri[1]] +
                            w[2] * measure.vertex_normals[tri[2]];
  best.normal = n.norm() > 1e-12 ? n.normalized() : triangle_normal(surface, best.node);
  return best;
}

}  // namespace shapeprint
