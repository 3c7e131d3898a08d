// Pictures: a labelled 2-D scatter plot (Figure 10's shape-space embedding), as PNG.
#pragma once

#include <string>
#include <vector>

namespace shapeprint {

struct ScatterPoint {
  double x = 0, y = 0;
  std::string text;   ///< drawn next to the point (may be empty)
  std::string group;  ///< points of one group share a colour; groups get a legend
};

/// Fits the points into the picture with equal scales on both axes (distances stay true).
/// Throws InputError when the file cannot be written.
void write_scatter_plot_png(const std::string& path, const std::string& title,
                            const std::vector<ScatterPoint>& points);

}  // namespace shapeprint
