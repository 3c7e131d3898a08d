// The line-plot picture: a PNG is written, and an unwritable path is a clear error.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "scratch.h"
#include "shapeprint/plot/line_plot.h"
#include "shapeprint/util/error.h"

using namespace shapeprint;

TEST(LinePlot, WritesAPngAndRejectsAnUnwritablePath) {
  const auto path = fixtures::scratch_dir() / "plot.png";
  const std::vector<PlotSeries> series = {{"a", {0.05, 0.1, 0.2}, {0.3, 0.2, 0.1}, false, 0},
                                          {"b", {0.05, 0.1, 0.2}, {0.2, 0.25, 0.05}, true, 0}};
  write_line_plot_png(path.string(), "title", "x", "y", series);
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_GT(std::filesystem::file_size(path), 1000u);
  EXPECT_THROW(write_line_plot_png("/nonexistent-dir/plot.png", "t", "x", "y", series), InputError);
}
