// The pictures (plot/): each writer's PNG read back through Cairo, checked for what it must show,
// and an unwritable path reported as an InputError naming it.
#include <cairo.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "scratch.h"
#include "shapeprint/plot/heatmap.h"
#include "shapeprint/plot/line_plot.h"
#include "shapeprint/plot/palette.h"
#include "shapeprint/plot/point_render.h"
#include "shapeprint/plot/scatter_plot.h"
#include "shapeprint/util/error.h"

using namespace shapeprint;

namespace {

using Rgb = std::array<double, 3>;

/// A PNG's pixels as RGB in [0, 1], read with Cairo.
struct Picture {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;

  explicit Picture(const std::filesystem::path& path) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
      cairo_surface_destroy(s);
      throw std::runtime_error(path.string() + ": not a PNG");
    }
    width = cairo_image_surface_get_width(s);
    height = cairo_image_surface_get_height(s);
    const int stride = cairo_image_surface_get_stride(s);
    const unsigned char* data = cairo_image_surface_get_data(s);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        std::uint32_t p;
        std::memcpy(&p, data + y * stride + 4 * x, 4);
        pixels.push_back({((p >> 16) & 255) / 255.0, ((p >> 8) & 255) / 255.0, (p & 255) / 255.0});
      }
    cairo_surface_destroy(s);
  }

  /// Pixels whose channel `c` exceeds both others by more than 0.3 (antialiased edges included)
  /// and whose column satisfies `in_columns`.
  int count_dominated_by(int c, const std::function<bool(int)>& in_columns) const {
    int n = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const Rgb& p = pixels[static_cast<std::size_t>(y) * width + x];
        if (in_columns(x) && p[c] - std::max(p[(c + 1) % 3], p[(c + 2) % 3]) > 0.3) ++n;
      }
    return n;
  }

  /// Pixels within `tolerance` (per channel) of `colour` whose column satisfies `in_columns`.
  int count(
      const Rgb& colour, double tolerance = 0.02,
      const std::function<bool(int)>& in_columns = [](int) { return true; }) const {
    int n = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        if (!in_columns(x)) continue;
        const Rgb& p = pixels[static_cast<std::size_t>(y) * width + x];
        if (std::abs(p[0] - colour[0]) <= tolerance && std::abs(p[1] - colour[1]) <= tolerance &&
            std::abs(p[2] - colour[2]) <= tolerance)
          ++n;
      }
    return n;
  }
};

double distance(const Rgb& a, const Rgb& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

std::string unwritable() { return "/nonexistent-dir/picture.png"; }

}  // namespace

TEST(Palette, CategoriesGetDistinctColoursInRange) {
  std::vector<Rgb> colours;
  for (int i = 0; i < 40; ++i) colours.push_back(categorical_colour(i));
  for (std::size_t i = 0; i < colours.size(); ++i) {
    for (double c : colours[i]) {
      EXPECT_GE(c, 0.0);
      EXPECT_LE(c, 1.0);
    }
    for (std::size_t j = 0; j < i; ++j) {
      // The first seven are well separated; later ones are at least told apart.
      EXPECT_GT(distance(colours[i], colours[j]), i < 7 ? 0.2 : 0.01) << i << " vs " << j;
    }
  }
  EXPECT_EQ(categorical_colour(12), categorical_colour(12));
}

TEST(LinePlot, DrawsEachSeriesInItsPaletteColour) {
  const auto path = fixtures::scratch_dir() / "plot.png";
  const std::vector<PlotSeries> series = {{"a", {0.05, 0.1, 0.2}, {0.3, 0.2, 0.1}, false, 0},
                                          {"b", {0.05, 0.1, 0.2}, {0.2, 0.25, 0.05}, true, 3}};
  write_line_plot_png(path.string(), "title", "x", "y", series);
  const Picture picture(path);
  EXPECT_GT(picture.count(categorical_colour(0)), 20);
  EXPECT_GT(picture.count(categorical_colour(3)), 20);
  EXPECT_EQ(picture.count(categorical_colour(1)), 0);  // no series asked for colour 1
  EXPECT_THROW(write_line_plot_png(unwritable(), "t", "x", "y", series), InputError);
}

TEST(Heatmap, ColoursCellsByValueFromDarkToYellow) {
  const auto path = fixtures::scratch_dir() / "heatmap.png";
  const Rgb low = {0.267, 0.005, 0.329}, high = {0.993, 0.906, 0.144};
  write_heatmap_png(path.string(), "t", {"a", "b", "c"}, {{1, 1, 1}, {1, 1, 1}, {1, 1, 0}});
  const Picture mostly_high(path);
  // Eight cells of value 1 and one of value 0 (each about 55 x 55 pixels, less the printed value).
  EXPECT_GT(mostly_high.count(high), 8 * 2000);
  EXPECT_GT(mostly_high.count(low), 2000);
  EXPECT_LT(mostly_high.count(low), 2 * 55 * 55);
  write_heatmap_png(path.string(), "t", {"a", "b", "c"}, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}});
  EXPECT_LT(Picture(path).count(high), 100);  // only the top of the colour bar
  EXPECT_THROW(write_heatmap_png(unwritable(), "t", {"a"}, {{0.5}}), InputError);
}

TEST(ScatterPlot, EachGroupHasItsOwnColour) {
  const auto path = fixtures::scratch_dir() / "scatter.png";
  write_scatter_plot_png(path.string(), "t",
                         {{0, 0, "p", "cups"}, {1, 0, "q", "cups"}, {0, 1, "r", "ants"}});
  const Picture picture(path);
  // Groups are coloured in the order of their names; each disc has a radius of 4.5 pixels.
  const int ants = picture.count(categorical_colour(0)),
            cups = picture.count(categorical_colour(1));
  EXPECT_GT(cups, ants);  // two cups (and a legend disc) against one ant
  EXPECT_GT(ants, 30);
  EXPECT_EQ(picture.count(categorical_colour(2)), 0);
  EXPECT_THROW(write_scatter_plot_png(unwritable(), "t", {{0, 0, "p", "g"}}), InputError);
}

TEST(PointRender, NearerPointsHideFartherOnesInEachView) {
  // A red square at z = 1 over a blue one at z = 0: seen down -z (left panel) only red shows;
  // seen down -x (right panel) both are edge-on lines side by side.
  std::vector<Eigen::Vector3d> points, colours;
  const Eigen::Vector3d red(1, 0, 0), blue(0, 0, 1);
  for (int i = 0; i <= 100; ++i)
    for (int j = 0; j <= 100; ++j)
      for (int layer = 0; layer < 2; ++layer) {
        points.emplace_back(i / 100.0, j / 100.0, layer);
        colours.push_back(layer ? red : blue);
      }
  const auto path = fixtures::scratch_dir() / "points.png";
  write_point_render_png(path.string(), "t", points, colours, {});
  const Picture picture(path);
  const int divide = 20 + 420 + 10;  // margin + panel + half a margin
  auto left = [&](int x) { return x < divide; };
  auto right = [&](int x) { return x >= divide; };
  const int red_channel = 0, blue_channel = 2;
  EXPECT_GT(picture.count_dominated_by(red_channel, left), 100 * 100);
  EXPECT_EQ(picture.count_dominated_by(blue_channel, left), 0);
  EXPECT_GT(picture.count_dominated_by(red_channel, right), 100);
  EXPECT_GT(picture.count_dominated_by(blue_channel, right), 100);
  EXPECT_THROW(write_point_render_png(unwritable(), "t", points, colours, {}), InputError);
}
