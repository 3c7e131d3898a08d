#include "shapeprint/plot/line_plot.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "png_canvas.h"
#include "shapeprint/plot/palette.h"

namespace shapeprint {

void write_line_plot_png(const std::string& path, const std::string& title,
                         const std::string& x_label, const std::string& y_label,
                         const std::vector<PlotSeries>& series) {
  double x_max = 0, y_max = 0;
  for (const auto& s : series)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      x_max = std::max(x_max, s.x[i]), y_max = std::max(y_max, s.y[i]);
  // Ticks at a round step (1, 2 or 5 times a power of ten), the axis ending on one.
  const double raw = (x_max > 0 ? x_max : 1.0) / 5;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double x_step = raw <= power       ? power
                        : raw <= 2 * power ? 2 * power
                        : raw <= 5 * power ? 5 * power
                                           : 10 * power;
  const int x_ticks = static_cast<int>(std::ceil((x_max > 0 ? x_max : 1.0) / x_step - 1e-9));
  x_max = x_step * x_ticks;
  y_max = std::max(0.1, std::ceil(y_max * 10 + 0.5) / 10);
  const double left = 70, right = 230, top = 40, bottom = 55, w = 480, h = 320;
  const int width = static_cast<int>(left + w + right), height = static_cast<int>(top + h + bottom);
  PngCanvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  auto px = [&](double x) { return left + x / x_max * w; };
  auto py = [&](double y) { return top + h - y / y_max * h; };
  auto text = [&](double x, double y, const std::string& s, double size) {
    canvas.text(x, y, s, size);
  };

  cairo_set_source_rgb(cr, 0, 0, 0);
  text(left, 24, title, 15);
  // Axes, ticks and grid.
  cairo_set_line_width(cr, 1);
  char label[32];
  for (int k = 0; k <= 5; ++k) {
    const double y = y_max * k / 5;
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, py(y));
    cairo_line_to(cr, left + w, py(y));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    std::snprintf(label, sizeof label, "%.2f", y);
    text(left - 40, py(y) + 4, label, 11);
  }
  for (int k = 0; k <= x_ticks; ++k) {
    std::snprintf(label, sizeof label, "%.3g", x_step * k);
    text(px(x_step * k) - 10, top + h + 16, label, 11);
  }
  cairo_rectangle(cr, left, top, w, h);
  cairo_stroke(cr);
  text(left + w / 2 - 30, top + h + 40, x_label, 12);
  cairo_save(cr);
  cairo_move_to(cr, 18, top + h / 2 + 40);
  cairo_rotate(cr, -M_PI / 2);
  cairo_set_font_size(cr, 12);
  cairo_show_text(cr, y_label.c_str());
  cairo_restore(cr);

  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& s = series[k];
    const auto c = categorical_colour(s.colour >= 0 ? s.colour : static_cast<int>(k));
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_set_line_width(cr, 2);
    const double dash[] = {6, 4};
    cairo_set_dash(cr, dash, s.dashed ? 2 : 0, 0);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (i == 0)
        cairo_move_to(cr, px(s.x[i]), py(s.y[i]));
      else
        cairo_line_to(cr, px(s.x[i]), py(s.y[i]));
    }
    cairo_stroke(cr);
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      cairo_arc(cr, px(s.x[i]), py(s.y[i]), 3, 0, 2 * M_PI);
      cairo_fill(cr);
    }
    const double ly = top + 14 + 20 * static_cast<double>(k);
    cairo_move_to(cr, left + w + 15, ly - 4);
    cairo_line_to(cr, left + w + 45, ly - 4);
    cairo_stroke(cr);
    cairo_set_dash(cr, dash, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(left + w + 52, ly, s.label, 11);
  }
  canvas.save(path);
}

}  // namespace shapeprint
