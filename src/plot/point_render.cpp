#include "shapeprint/plot/point_render.h"

#include <algorithm>
#include <numeric>

#include "png_canvas.h"

namespace shapeprint {

void write_point_render_png(const std::string& path, const std::string& title,
                            const std::vector<Eigen::Vector3d>& points,
                            const std::vector<Eigen::Vector3d>& colours,
                            const std::vector<std::pair<std::string, Eigen::Vector3d>>& legend) {
  const double panel = 420, margin = 20, top = 45, legend_width = 150;
  PngCanvas canvas(static_cast<int>(2 * panel + 3 * margin + legend_width),
                   static_cast<int>(top + panel + margin));
  cairo_t* cr = canvas.cr();
  canvas.text(margin, 28, title, 15);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const Eigen::Vector3d& p : points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double span = std::max((hi - lo).maxCoeff(), 1e-12);
  const Eigen::Vector3d mid = (lo + hi) / 2;
  const double scale = (panel - 20) / span;
  // Each panel: horizontal axis, vertical axis, depth axis (towards the viewer), direction of h.
  const int axes[2][3] = {{0, 1, 2}, {2, 1, 0}};
  const double h_sign[2] = {1, -1};
  for (int view = 0; view < 2; ++view) {
    const double ox = margin + view * (panel + margin) + panel / 2, oy = top + panel / 2;
    cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
    cairo_rectangle(cr, ox - panel / 2, oy - panel / 2, panel, panel);
    cairo_stroke(cr);
    const int h = axes[view][0], v = axes[view][1], d = axes[view][2];
    std::vector<std::size_t> order(points.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return points[a][d] < points[b][d]; });
    for (std::size_t i : order) {
      const Eigen::Vector3d& p = points[i];
      cairo_set_source_rgb(cr, colours[i].x(), colours[i].y(), colours[i].z());
      cairo_rectangle(cr, ox + h_sign[view] * scale * (p[h] - mid[h]) - 0.8,
                      oy - scale * (p[v] - mid[v]) - 0.8, 1.6, 1.6);
      cairo_fill(cr);
    }
  }
  for (std::size_t k = 0; k < legend.size(); ++k) {
    const double x = 2 * panel + 2.5 * margin, y = top + 10 + 18.0 * k;
    const Eigen::Vector3d& c = legend[k].second;
    cairo_set_source_rgb(cr, c.x(), c.y(), c.z());
    cairo_rectangle(cr, x, y - 9, 10, 10);
    cairo_fill(cr);
    canvas.text(x + 16, y, legend[k].first, 11);
  }
  canvas.save(path);
}

}  // namespace shapeprint
