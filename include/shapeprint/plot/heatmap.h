// Pictures: a labelled heat map of a square matrix of values in [0, 1] (Figure 5), as PNG.
#pragma once

#include <string>
#include <vector>

namespace shapeprint {

/// Writes `values` (rows x cols, row-major, each in [0, 1]) as a heat map with the row/column
/// `labels`, the value printed in each cell and a colour bar. Throws InputError on failure.
void write_heatmap_png(const std::string& path, const std::string& title,
                       const std::vector<std::string>& labels,
                       const std::vector<std::vector<double>>& values);

}  // namespace shapeprint
