#include "shapeprint/geometry/surface.h"

#include <open3d/geometry/BoundingVolume.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "shapeprint/geometry/principal_axes.h"

namespace shapeprint {

namespace {

/// Extents of the points along their principal axes (largest first): a box that turns with them.
Eigen::Vector3d principal_extents(const std::vector<Eigen::Vector3d>& points) {
  const PrincipalAxes principal = principal_axes(points);
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY), high = -low;
  for (const auto& p : points) {
    const Eigen::Vector3d q = principal.axes.transpose() * (p - principal.mean);
    low = low.cwiseMin(q), high = high.cwiseMax(q);
  }
  const Eigen::Vector3d extents = high - low;
  return extents.reverse();  // the solver sorts eigenvalues increasing
}

}  // namespace

double bounding_box_diagonal(const Surface& surface) {
  using open3d::geometry::OrientedBoundingBox;
  if (surface.vertices.empty()) return 0.0;
  const Eigen::Vector3d extents = principal_extents(surface.vertices);
  // Qhull needs four points spanning three dimensions, and on fewer (a triangle, a flat sheet, a
  // line) it prints warnings on stderr even in its joggled mode, as it does on sheets up to a few
  // hundred-millionths of their size thick ("the initial hull is narrow"): those get their
  // principal box, which turns with them as the hull's does and, that thin, has the same size.
  const bool flat = extents[2] < 1e-6 * extents[0];
  if (surface.vertices.size() < 4 || !(extents[0] > 0) || flat) return extents.norm();
  try {
    return OrientedBoundingBox::CreateFromPoints(surface.vertices).extent_.norm();
  } catch (const std::exception&) {
    // Refused as degenerate although not flat by the test above: the joggled mode accepts it
    // (the joggle is far below the box's size, and seeded).
    return OrientedBoundingBox::CreateFromPoints(surface.vertices, /*robust=*/true).extent_.norm();
  }
}

double mesh_area(const Surface& surface) {
  double area = 0.0;
  for (const auto& t : surface.triangles) {
    const auto& a = surface.vertices[t[0]];
    area += 0.5 * (surface.vertices[t[1]] - a).cross(surface.vertices[t[2]] - a).norm();
  }
  return area;
}

Surface as_oriented_cloud(const Surface& surface) {
  if (surface.is_point_cloud()) return surface;
  Surface cloud;
  cloud.name = surface.name;
  cloud.vertices = surface.vertices;
  cloud.normals.assign(surface.vertices.size(), Eigen::Vector3d::Zero());
  for (const Eigen::Vector3i& t : surface.triangles) {
    const Eigen::Vector3d& a = surface.vertices[t[0]];
    // The cross product's length is twice the area: an area weight for free.
    const Eigen::Vector3d n = (surface.vertices[t[1]] - a).cross(surface.vertices[t[2]] - a);
    for (int k = 0; k < 3; ++k) cloud.normals[t[k]] += n;
  }
  for (Eigen::Vector3d& n : cloud.normals)
    if (n.norm() > 0) n.normalize();
  return cloud;
}

std::vector<Eigen::Vector3d> transformed(std::span<const Eigen::Vector3d> points,
                                         const Eigen::Matrix4d& motion) {
  const Eigen::Matrix3d r = motion.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = motion.topRightCorner<3, 1>();
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const Eigen::Vector3d& p : points) out.push_back(r * p + t);
  return out;
}

std::vector<Eigen::Vector3d> rotated(std::span<const Eigen::Vector3d> directions,
                                     const Eigen::Matrix4d& motion) {
  const Eigen::Matrix3d r = motion.topLeftCorner<3, 3>();
  std::vector<Eigen::Vector3d> out;
  out.reserve(directions.size());
  for (const Eigen::Vector3d& n : directions) out.push_back(r * n);
  return out;
}

void append_points(Surface& into, const Surface& part) {
  into.vertices.insert(into.vertices.end(), part.vertices.begin(), part.vertices.end());
  if (part.normals.size() == part.vertices.size())
    into.normals.insert(into.normals.end(), part.normals.begin(), part.normals.end());
}

Surface transformed(const Surface& surface, const Eigen::Matrix4d& motion) {
  Surface out = surface;
  out.vertices = transformed(surface.vertices, motion);
  out.normals = rotated(surface.normals, motion);
  if (surface.viewpoint)
    out.viewpoint =
        motion.topLeftCorner<3, 3>() * *surface.viewpoint + motion.topRightCorner<3, 1>();
  return out;
}

std::vector<Eigen::Vector3d> vertex_sample(const Surface& surface, std::size_t max_points) {
  std::vector<Eigen::Vector3d> out;
  if (max_points == 0) return out;
  const std::size_t stride = (surface.vertices.size() + max_points - 1) / max_points;
  for (std::size_t k = 0; k < surface.vertices.size(); k += std::max<std::size_t>(1, stride))
    out.push_back(surface.vertices[k]);
  return out;
}

}  // namespace shapeprint
