#include "shapeprint/plot/heatmap.h"

#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "png_canvas.h"

namespace shapeprint {
namespace {

/// A perceptually ordered dark-blue -> teal -> yellow ramp (viridis-like control points).
std::array<double, 3> colour(double v) {
  static const std::array<std::array<double, 3>, 5> stops = {{{0.267, 0.005, 0.329},
                                                              {0.230, 0.322, 0.546},
                                                              {0.128, 0.567, 0.551},
                                                              {0.369, 0.789, 0.383},
                                                              {0.993, 0.906, 0.144}}};
  v = std::clamp(v, 0.0, 1.0) * (stops.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(v), stops.size() - 2);
  const double t = v - i;
  return {stops[i][0] * (1 - t) + stops[i + 1][0] * t, stops[i][1] * (1 - t) + stops[i + 1][1] * t,
          stops[i][2] * (1 - t) + stops[i + 1][2] * t};
}

}  // namespace

void write_heatmap_png(const std::string& path, const std::string& title,
                       const std::vector<std::string>& labels,
                       const std::vector<std::vector<double>>& values) {
  const int n = static_cast<int>(labels.size());
  const double cell = n <= 12 ? 56 : std::max(14.0, 672.0 / n);
  const double font = std::min(13.0, cell * 0.45);
  std::size_t longest = 0;
  for (const auto& l : labels) longest = std::max(longest, l.size());
  const double margin = 12 + font * 0.62 * static_cast<double>(longest);
  const double top = 40 + margin;
  const int width = static_cast<int>(margin + n * cell + 90);
  const int height = static_cast<int>(top + n * cell + 20);

  PngCanvas canvas(width, height);
  cairo_t* cr = canvas.cr();
  canvas.text(10, 22, title, 15);

  cairo_set_font_size(cr, font);
  for (int i = 0; i < n; ++i) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, labels[i].c_str(), &ext);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, margin - 6 - ext.x_advance, top + (i + 0.5) * cell + font * 0.35);
    cairo_show_text(cr, labels[i].c_str());
    cairo_save(cr);
    cairo_move_to(cr, margin + (i + 0.5) * cell + font * 0.35, top - 6);
    cairo_rotate(cr, -M_PI / 2);
    cairo_show_text(cr, labels[i].c_str());
    cairo_restore(cr);
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double v = values[i][j];
      auto [r, g, b] = colour(v);
      cairo_set_source_rgb(cr, r, g, b);
      cairo_rectangle(cr, margin + j * cell, top + i * cell, cell - 1, cell - 1);
      cairo_fill(cr);
      if (cell >= 28) {
        char text[16];
        std::snprintf(text, sizeof(text), "%.2f", v);
        cairo_text_extents_t ext;
        cairo_text_extents(cr, text, &ext);
        const double lum = 0.3 * r + 0.59 * g + 0.11 * b;
        cairo_set_source_rgb(cr, lum > 0.5 ? 0 : 1, lum > 0.5 ? 0 : 1, lum > 0.5 ? 0 : 1);
        cairo_move_to(cr, margin + (j + 0.5) * cell - ext.x_advance / 2,
                      top + (i + 0.5) * cell + font * 0.35);
        cairo_show_text(cr, text);
      }
    }
  }
  // Colour bar.
  const double bar_x = margin + n * cell + 20, bar_h = n * cell;
  for (int k = 0; k < 100; ++k) {
    auto [r, g, b] = colour(1.0 - k / 99.0);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_rectangle(cr, bar_x, top + bar_h * k / 100.0, 16, bar_h / 100.0 + 1);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 11);
  cairo_move_to(cr, bar_x + 20, top + 10);
  cairo_show_text(cr, "1.0");
  cairo_move_to(cr, bar_x + 20, top + bar_h);
  cairo_show_text(cr, "0.0");

  canvas.save(path);
}

}  // namespace shapeprint
