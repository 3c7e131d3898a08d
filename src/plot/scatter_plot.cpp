#include "shapeprint/plot/scatter_plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "png_canvas.h"
#include "shapeprint/plot/palette.h"

namespace shapeprint {

void write_scatter_plot_png(const std::string& path, const std::string& title,
                            const std::vector<ScatterPoint>& points) {
  std::map<std::string, int> groups;
  for (const ScatterPoint& p : points) groups.emplace(p.group, 0);
  int next = 0;
  for (auto& [name, index] : groups) index = next++;

  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const ScatterPoint& p : points)
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  if (points.empty()) x0 = y0 = 0, x1 = y1 = 1;
  const double span = std::max({x1 - x0, y1 - y0, 1e-12});
  const double left = 40, top = 50, side = 640, legend = 170;
  const int width = static_cast<int>(left + side + 40 + legend);
  const int height = static_cast<int>(top + side + 40);
  const double scale = side / span;
  const double cx = left + side / 2 - scale * (x0 + x1) / 2;
  const double cy = top + side / 2 + scale * (y0 + y1) / 2;

  PngCanvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  canvas.text(left, 28, title, 15);
  cairo_set_source_rgb(cr, 0.85, 0.85, 0.85);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, left - 20, top - 20, side + 40, side + 40);
  cairo_stroke(cr);

  cairo_set_font_size(cr, 9);
  for (const ScatterPoint& p : points) {
    const auto c = categorical_colour(groups[p.group]);
    const double u = cx + scale * p.x, v = cy - scale * p.y;
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_arc(cr, u, v, 4.5, 0, 2 * M_PI);
    cairo_fill(cr);
    if (!p.text.empty()) {
      cairo_set_source_rgb(cr, 0.25, 0.25, 0.25);
      cairo_move_to(cr, u + 6, v - 3);
      cairo_show_text(cr, p.text.c_str());
    }
  }
  cairo_set_font_size(cr, 11);
  for (const auto& [name, index] : groups) {
    const auto c = categorical_colour(index);
    const double y = top + 18.0 * index;
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_arc(cr, left + side + 45, y - 4, 5, 0, 2 * M_PI);
    cairo_fill(cr);
    canvas.text(left + side + 56, y, name.empty() ? "(no label)" : name, 11);
  }
  canvas.save(path);
}

}  // namespace shapeprint
