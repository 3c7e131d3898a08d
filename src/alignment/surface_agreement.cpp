#include "shapeprint/alignment/surface_agreement.h"

#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "shapeprint/util/invariant_random.h"
#include "single_threaded_openmp.h"

namespace shapeprint {
namespace {

namespace reg = open3d::pipelines::registration;
using open3d::geometry::PointCloud;

/// The points with the tangent planes of their `neighbours` nearest points (Open3D turns each
/// to face as the given normal), or with the given normals.
PointCloud as_cloud(const OrientedPoints& p, int neighbours) {
  PointCloud cloud;
  cloud.points_ = p.points;
  cloud.normals_ = p.normals;
  if (neighbours >= 3 && p.points.size() > static_cast<std::size_t>(neighbours))
    cloud.EstimateNormals(open3d::geometry::KDTreeSearchParamKNN(neighbours), false);
  return cloud;
}

/// Share of `moved`'s points whose nearest point of `target` lies within max_distance and whose
/// distance to that point's tangent plane is at most plane_distance.
double agreeing_share(const PointCloud& moved, const PointCloud& target,
                      const open3d::geometry::KDTreeFlann& tree, const SurfaceAgreementOptions& o) {
  if (moved.points_.empty()) return 0.0;
  std::vector<int> index(1);
  std::vector<double> d2(1);
  std::size_t agree = 0;
  for (const Eigen::Vector3d& x : moved.points_) {
    if (tree.SearchHybrid(x, o.max_distance, 1, index, d2) < 1) continue;
    const Eigen::Vector3d& y = target.points_[index[0]];
    agree += std::abs(target.normals_[index[0]].dot(x - y)) <= o.plane_distance;
  }
  return static_cast<double>(agree) / static_cast<double>(moved.points_.size());
}

/// Root mean square distance of the points from their centroid, and the centroid.
std::pair<double, Eigen::Vector3d> rms_radius(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : points) centre += x;
  centre /= static_cast<double>(points.size());
  double sum = 0;
  for (const Eigen::Vector3d& x : points) sum += (x - centre).squaredNorm();
  return {std::sqrt(sum / static_cast<double>(points.size())), centre};
}

/// `a_to_b` followed by the scaling about the moved a's centroid that gives it b's RMS radius.
Eigen::Matrix4d matched_in_size(const OrientedPoints& a, const OrientedPoints& b,
                                const Eigen::Matrix4d& a_to_b) {
  const auto [ra, ca] = rms_radius(transformed(a.points, a_to_b));
  const double k = rms_radius(b.points).first / ra;
  if (!(k > 0) || !std::isfinite(k)) return a_to_b;
  Eigen::Matrix4d scaling = Eigen::Matrix4d::Identity();
  scaling.topLeftCorner<3, 3>() *= k;
  scaling.topRightCorner<3, 1>() = (1 - k) * ca;
  return scaling * a_to_b;
}

}  // namespace

OrientedPoints area_sample(const Surface& surface, std::size_t count, double scale,
                           std::uint64_t seed) {
  OrientedPoints out;
  if (surface.is_point_cloud()) {
    const std::size_t n = surface.vertices.size();
    if (surface.normals.size() != n)
      throw std::invalid_argument(surface.name + ": a cloud needs one normal per point");
    const std::size_t step =
        std::max<std::size_t>(1, (n + count - 1) / std::max<std::size_t>(count, 1));
    for (std::size_t i = 0; i < n; i += step) {
      out.points.push_back(scale * surface.vertices[i]);
      out.normals.push_back(surface.normals[i]);
    }
    return out;
  }
  std::vector<double> cumulative;
  std::vector<Eigen::Vector3d> normals;
  cumulative.reserve(surface.triangles.size());
  double total = 0;
  for (const Eigen::Vector3i& f : surface.triangles) {
    const Eigen::Vector3d& a = surface.vertices[f[0]];
    const Eigen::Vector3d cross = (surface.vertices[f[1]] - a).cross(surface.vertices[f[2]] - a);
    total += 0.5 * cross.norm();
    cumulative.push_back(total);
    normals.push_back(cross.normalized());
  }
  if (!(total > 0)) return out;
  ElementRng rng = element_rng(seed, 0, 0x5a3f);
  out.points.reserve(count);
  out.normals.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    // upper_bound skips triangles of zero area (their cumulative equals the previous one's).
    const std::size_t t = std::min<std::size_t>(
        std::upper_bound(cumulative.begin(), cumulative.end(), uniform01(rng) * total) -
            cumulative.begin(),
        cumulative.size() - 1);
    double u = uniform01(rng), v = uniform01(rng);
    if (u + v > 1) u = 1 - u, v = 1 - v;
    const Eigen::Vector3i& f = surface.triangles[t];
    const Eigen::Vector3d& a = surface.vertices[f[0]];
    out.points.push_back(scale *
                         (a + u * (surface.vertices[f[1]] - a) + v * (surface.vertices[f[2]] - a)));
    out.normals.push_back(normals[t]);
  }
  return out;
}

SurfaceAgreement surface_agreement(const OrientedPoints& a, const OrientedPoints& b,
                                   const Eigen::Matrix4d& a_to_b,
                                   const SurfaceAgreementOptions& o) {
  SurfaceAgreement out;
  out.a_to_b = a_to_b;
  if (a.points.empty() || b.points.empty()) return out;
  const SingleThreadedOpenMP one_thread;
  const PointCloud ca = as_cloud(a, o.normal_neighbours), cb = as_cloud(b, o.normal_neighbours);
  out.a_to_b = reg::RegistrationICP(ca, cb, o.icp_distance, matched_in_size(a, b, a_to_b),
                                    reg::TransformationEstimationPointToPlane(),
                                    reg::ICPConvergenceCriteria(1e-7, 1e-7, o.icp_iterations))
                   .transformation_;
  const open3d::geometry::KDTreeFlann tree_a(ca), tree_b(cb);
  PointCloud a_moved = ca, b_moved = cb;
  a_moved.Transform(out.a_to_b);
  b_moved.Transform(out.a_to_b.inverse());
  out.share =
      std::min(agreeing_share(a_moved, cb, tree_b, o), agreeing_share(b_moved, ca, tree_a, o));
  return out;
}

}  // namespace shapeprint
