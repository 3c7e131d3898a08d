#include "shapeprint/alignment/free_space.h"

#include "shapeprint/geometry/point_grid.h"

namespace shapeprint {

double free_space_violation(const std::vector<Eigen::Vector3d>& points, const Surface& cloud,
                            const ScannerView& view, double tolerance) {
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
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d d = p - view.position;
    const double r = d.norm();
    if (r <= 0) continue;
    int nearest = -1;
    double best = (1.5 * pixel) * (1.5 * pixel);
    grid.visit_ball(d / r, 1.5 * pixel, [&](int i, double d2) {
      if (d2 < best || (d2 == best && i < nearest)) best = d2, nearest = i;
    });
    if (nearest < 0) continue;
    ++covered;
    in_front += r + tolerance < ranges[nearest];
  }
  return covered < 50 ? 0.0 : static_cast<double>(in_front) / covered;
}

}  // namespace shapeprint
