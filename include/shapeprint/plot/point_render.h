// Pictures: a coloured point set seen from two sides (orthographic, nearer points drawn over
// farther ones), e.g. aligned scans coloured by scan, as PNG.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace shapeprint {

/// Left panel: looking down -z (x right, y up); right panel: looking down -x (z left, y up).
/// `colours` (RGB in [0, 1]) has one entry per point; `legend` lists (label, colour) pairs.
void write_point_render_png(const std::string& path, const std::string& title,
                            const std::vector<Eigen::Vector3d>& points,
                            const std::vector<Eigen::Vector3d>& colours,
                            const std::vector<std::pair<std::string, Eigen::Vector3d>>& legend);

}  // namespace shapeprint
