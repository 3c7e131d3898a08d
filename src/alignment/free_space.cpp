#include "shapeprint/alignment/free_space.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "shapeprint/geometry/point_grid.h"

namespace shapeprint {

double free_space_violation(const std::vector<Eigen::Vector3d>& points, const Surface& cloud,
                            const ScannerView& view, double tolerance,
                            const std::vector<Eigen::Vector3d>& normals) {
  const double grazing = std::cos(75 * M_PI / 180);
  // Rays as unit directions from the scanner: neighbouring directions are neighbouring pixels.
  std::vector<Eigen::Vector3d> directions;
  std::vector<double> ranges;
  for (std::size_t i = view.first; i < view.last; ++i) {
    const Eigen::Vector3d d = cloud.vertices[i] - view.position;
    const double r = d.norm();
    if (r <= 0) continue;
    directions.push_back(d / r);
    ranges.push_back(r);
  }
  if (directions.size() < 2) return 0.0;
  const double pixel = median_neighbour_distance(directions);
  if (!(pixel > 0)) return 0.0;
  const PointGrid grid(directions, pixel);
  std::size_t covered = 0, in_front = 0;
  const bool with_normals = normals.size() == points.size();
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Eigen::Vector3d d = points[k] - view.position;
    const double r = d.norm();
    if (r <= 0) continue;
    if (with_normals && std::abs(normals[k].dot(d)) < grazing * r) continue;
    // The nearest surface any ray within 1.5 pixels saw: at a depth edge the rays beside a
    // point hit the near and the far side, and only in front of both was the space seen empty.
    double nearest_range = std::numeric_limits<double>::infinity();
    grid.visit_ball(d / r, 1.5 * pixel,
                    [&](int i, double) { nearest_range = std::min(nearest_range, ranges[i]); });
    if (nearest_range == std::numeric_limits<double>::infinity()) continue;
    ++covered;
    in_front += r + tolerance < nearest_range;
  }
  return covered < 50 ? 0.0 : static_cast<double>(in_front) / covered;
}

std::vector<ScannerView> own_view(const Surface& scan) {
  if (!scan.viewpoint) return {};
  return {{*scan.viewpoint, 0, scan.vertices.size()}};
}

}  // namespace shapeprint
