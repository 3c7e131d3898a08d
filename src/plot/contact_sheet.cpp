#include "shapeprint/plot/contact_sheet.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <numeric>

#include "png_canvas.h"
#include "shapeprint/util/format.h"

namespace shapeprint {
namespace {

constexpr int kColumns = 4;
constexpr double kCell = 240, kMargin = 16, kTop = 44, kCaption = 30;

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

void draw(cairo_t* cr, const std::vector<Eigen::Vector3d>& points, double x0, double y0) {
  if (points.empty()) return;
  const std::vector<Eigen::Vector3d> framed = principal_frame(points);
  Eigen::Vector3d lo = framed[0], hi = framed[0];
  for (const auto& p : framed) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-12});
  const double scale = (kCell - 20) / span, depth = std::max(hi.z() - lo.z(), 1e-12);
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
    cairo_rectangle(cr, x0 + kCell / 2 + scale * (p.x() - mid.x()) - 0.9,
                    y0 + kCell / 2 - scale * (p.y() - mid.y()) - 0.9, 1.8, 1.8);
    cairo_fill(cr);
  }
}

}  // namespace

void write_contact_sheet_png(const std::string& path, const std::string& title,
                             const std::vector<Thumbnail>& thumbnails) {
  const int n = static_cast<int>(thumbnails.size());
  const int columns = std::min(kColumns, std::max(1, n)), rows = (n + kColumns - 1) / kColumns;
  PngCanvas canvas(static_cast<int>(columns * (kCell + kMargin) + kMargin),
                   static_cast<int>(kTop + std::max(1, rows) * (kCell + kCaption + kMargin)));
  cairo_t* cr = canvas.cr();
  canvas.text(kMargin, 28, title, 15);
  for (int k = 0; k < n; ++k) {
    const double x = kMargin + (k % kColumns) * (kCell + kMargin),
                 y = kTop + (k / kColumns) * (kCell + kCaption + kMargin);
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_rectangle(cr, x, y, kCell, kCell);
    cairo_stroke(cr);
    draw(cr, thumbnails[k].points, x, y);
    canvas.text(x, y + kCell + 18, fit_columns(thumbnails[k].caption, 40), 11);
  }
  canvas.save(path);
}

}  // namespace shapeprint
