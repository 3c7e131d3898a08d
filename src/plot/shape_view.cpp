#include "shape_view.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numeric>

namespace shapeprint {
namespace {

/// The points in their principal-axes frame about their mean: x the largest axis, z the smallest.
std::vector<Eigen::Vector3d> principal_frame(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(std::max<std::size_t>(1, points.size()));
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  for (const auto& p : points) covariance += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
  // Eigenvalues ascend: reverse so that the largest axis comes first.
  Eigen::Matrix3d axes = solver.eigenvectors().rowwise().reverse().transpose();
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(axes * (p - mean));
  return out;
}

}  // namespace

void draw_shape_view(cairo_t* cr, const std::vector<Eigen::Vector3d>& points, double x0, double y0,
                     double cell) {
  if (points.empty()) return;
  const std::vector<Eigen::Vector3d> framed = principal_frame(points);
  Eigen::Vector3d lo = framed[0], hi = framed[0];
  for (const auto& p : framed) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-12});
  const double scale = (cell - 20) / span, depth = std::max(hi.z() - lo.z(), 1e-12);
  const double dot = std::max(1.8, 1.8 * cell / 240);  // 1.8 in a contact sheet's cells
  const Eigen::Vector3d mid = (lo + hi) / 2;
  std::vector<std::size_t> order(framed.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // Far points first, so near ones are drawn over them.
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return framed[a].z() < framed[b].z(); });
  for (std::size_t i : order) {
    const Eigen::Vector3d& p = framed[i];
    const double shade = 0.75 - 0.6 * (p.z() - lo.z()) / depth;
    cairo_set_source_rgb(cr, shade * 0.55, shade * 0.7, shade);
    cairo_rectangle(cr, x0 + cell / 2 + scale * (p.x() - mid.x()) - dot / 2,
                    y0 + cell / 2 - scale * (p.y() - mid.y()) - dot / 2, dot, dot);
    cairo_fill(cr);
  }
}

}  // namespace shapeprint
