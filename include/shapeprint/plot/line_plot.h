// Pictures: a line plot of a few series over a shared x axis (Figure 6), as PNG.
#pragma once

#include <string>
#include <vector>

namespace shapeprint {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;  ///< equal sizes
  bool dashed = false;
  int colour = -1;  ///< palette index; -1 = the series' position
};

/// Writes the series on axes from 0 past the largest x and y (y rounded up to a tenth), with a
/// legend; dashed series are drawn dashed. Throws InputError when the file cannot be written.
void write_line_plot_png(const std::string& path, const std::string& title,
                         const std::string& x_label, const std::string& y_label,
                         const std::vector<PlotSeries>& series);

}  // namespace shapeprint
