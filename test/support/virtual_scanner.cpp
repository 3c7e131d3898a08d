#include "virtual_scanner.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>

namespace shapeprint::fixtures {
namespace {

struct SurfaceSample {
  std::vector<Eigen::Vector3d> points, normals;
};

// Uniform by area: each triangle gets floor(area / spacing^2) points plus one more with the
// remaining probability, drawn uniformly inside it.
SurfaceSample dense_sample(const Surface& mesh, double spacing, std::mt19937_64& rng) {
  SurfaceSample out;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]],
                          &c = mesh.vertices[t[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (!(area > 0)) continue;
    const double expected = area / (spacing * spacing);
    const auto count = static_cast<long>(expected) + (unit(rng) < expected - std::floor(expected));
    const Eigen::Vector3d normal = cross.normalized();
    for (long k = 0; k < count; ++k) {
      double u = unit(rng), v = unit(rng);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      out.points.push_back(a + u * (b - a) + v * (c - a));
      out.normals.push_back(normal);
    }
  }
  return out;
}

// Scanner frame: origin at the scanner, +z towards the target, +x horizontal.
Eigen::Isometry3d scanner_pose(const Eigen::Vector3d& position, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - position).normalized();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  if (std::abs(z.dot(up)) > 0.99) up = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d x = up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = position;
  return pose;
}

}  // namespace

std::vector<VirtualScan> virtual_scans(const Surface& mesh, const VirtualScannerOptions& o) {
  if (mesh.triangles.empty()) throw std::invalid_argument("a virtual scan needs a triangle mesh");
  const double diagonal = bounding_box_diagonal(mesh);
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d centre = (lo + hi) / 2;
  std::mt19937_64 rng(o.seed);
  const SurfaceSample sample = dense_sample(mesh, o.sample_spacing * diagonal, rng);

  std::vector<std::pair<double, double>> views;  // (azimuth, elevation), radians
  for (int k = 0; k < o.views_around; ++k)
    views.push_back({2 * M_PI * k / o.views_around, o.elevation_deg * M_PI / 180});
  for (int k = 0; k < o.views_above; ++k)
    views.push_back({2 * M_PI * k / std::max(1, o.views_above) + M_PI / 8, M_PI / 3});

  // The field of view holds the bounding sphere: tan(half angle) = r / sqrt(d^2 - r^2).
  const double r = diagonal / 2, d = o.distance * diagonal;
  const double half_tan = r / std::sqrt(d * d - r * r);
  const double focal = o.resolution / (2 * half_tan);  // pixels per unit of x/z
  const double cos_max = std::cos(o.max_incidence_deg * M_PI / 180);
  const std::string name = std::filesystem::path(mesh.name).stem().string();
  std::normal_distribution<double> noise(0.0, o.noise * diagonal);

  std::vector<VirtualScan> out;
  for (std::size_t v = 0; v < views.size(); ++v) {
    const auto [azimuth, elevation] = views[v];
    const Eigen::Vector3d direction(std::cos(elevation) * std::cos(azimuth),
                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    const Eigen::Isometry3d pose = scanner_pose(centre + d * direction, centre);
    const Eigen::Isometry3d to_scanner = pose.inverse();
    const int n = o.resolution;
    std::vector<double> depth(static_cast<std::size_t>(n) * n,
                              std::numeric_limits<double>::infinity());
    std::vector<int> winner(depth.size(), -1);
    for (std::size_t i = 0; i < sample.points.size(); ++i) {
      const Eigen::Vector3d p = to_scanner * sample.points[i];
      if (p.z() <= 0) continue;
      const int px = static_cast<int>(std::floor(focal * p.x() / p.z() + n / 2.0));
      const int py = static_cast<int>(std::floor(focal * p.y() / p.z() + n / 2.0));
      if (px < 0 || py < 0 || px >= n || py >= n) continue;
      const std::size_t cell = static_cast<std::size_t>(py) * n + px;
      if (p.z() < depth[cell]) depth[cell] = p.z(), winner[cell] = static_cast<int>(i);
    }
    VirtualScan scan;
    scan.name = name + "_view" + std::to_string(v);
    scan.scan.name = scan.name;
    scan.to_world = pose;
    for (int w : winner) {
      if (w < 0) continue;
      const Eigen::Vector3d p = to_scanner * sample.points[w];
      // Every surface hides what lies behind it, but one seen too obliquely returns nothing.
      // (Either side: meshes do not all orient their triangles alike.)
      const Eigen::Vector3d normal = to_scanner.linear() * sample.normals[w];
      if (std::abs(normal.dot(p.normalized())) < cos_max) continue;
      scan.scan.vertices.push_back(p + noise(rng) * p.normalized());  // error along the ray
    }
    out.push_back(std::move(scan));
  }
  return out;
}

}  // namespace shapeprint::fixtures
