#include "shapeprint/geometry/point_grid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace shapeprint {

PointGrid::PointGrid(const std::vector<Eigen::Vector3d>& points, double cell) {
  if (points.empty()) return;
  Eigen::Array3d lo = points[0].array(), hi = lo;
  for (const auto& p : points) lo = lo.min(p.array()), hi = hi.max(p.array());
  const double budget = std::max(8.0 * points.size(), 32768.0);
  const Eigen::Array3d span = hi - lo;
  cell = std::max(cell, span.maxCoeff() * 1e-9 + std::numeric_limits<double>::min());
  // Grow the cell until the box fits the budget.
  while (((span / cell).floor() + 1).prod() > budget) cell *= 1.26;
  inverse_cell_ = 1.0 / cell;
  origin_ = lo;
  cells_ = (span * inverse_cell_).floor().cast<int>() + 1;

  const int n = static_cast<int>(points.size());
  std::vector<int> cell_of(n);
  begin_.assign(static_cast<std::size_t>(cells_.prod()) + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Array3i c =
        ((points[i].array() - origin_) * inverse_cell_).floor().cast<int>().min(cells_ - 1);
    cell_of[i] = (c.x() * cells_[1] + c.y()) * cells_[2] + c.z();
    ++begin_[cell_of[i] + 1];
  }
  std::partial_sum(begin_.begin(), begin_.end(), begin_.begin());
  std::vector<int> next(begin_.begin(), begin_.end() - 1);
  sorted_.resize(n);
  order_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int k = next[cell_of[i]]++;
    sorted_[k] = points[i];
    order_[k] = i;
  }
}

int PointGrid::nearest(const Eigen::Vector3d& p) const {
  if (sorted_.empty()) return -1;
  // Grow the ball until it holds a point: every point within the radius has been seen, so the
  // closest of them is the nearest. The ball covers the whole grid eventually.
  for (double radius = 1.0 / inverse_cell_;; radius *= 2) {
    int best = -1;
    double best_d2 = std::numeric_limits<double>::infinity();
    visit_ball(p, radius, [&](int i, double d2) {
      if (d2 < best_d2 || (d2 == best_d2 && i < best)) best = i, best_d2 = d2;
    });
    if (best >= 0) return best;
  }
}

void PointGrid::nearest_k(const Eigen::Vector3d& p, int k, std::vector<std::pair<double, int>>& out,
                          double start_radius) const {
  out.clear();
  k = std::min(k, static_cast<int>(sorted_.size()));
  if (k <= 0) return;
  // A ball holding at least k points holds the k nearest.
  for (double radius = start_radius > 0 ? start_radius : 1.0 / inverse_cell_;
       static_cast<int>(out.size()) < k; radius *= 2) {
    out.clear();
    visit_ball(p, radius, [&](int i, double d2) { out.emplace_back(d2, i); });
  }
  std::nth_element(out.begin(), out.begin() + (k - 1), out.end());
  out.resize(k);
  std::sort(out.begin(), out.end());
}

double median_neighbour_distance(const std::vector<Eigen::Vector3d>& points) {
  const int n = static_cast<int>(points.size());
  if (n < 2) return 0.0;
  Eigen::Array3d lo = points[0].array(), hi = lo;
  for (const auto& p : points) lo = lo.min(p.array()), hi = hi.max(p.array());
  // Cells about as wide as the spacing of a surface that fills its box's diagonal squared.
  const double cell = (hi - lo).matrix().norm() / std::sqrt(static_cast<double>(n));
  if (!(cell > 0)) return 0.0;  // every point in one place (a ball of radius 0 never grows)
  const PointGrid grid(points, cell);
  std::vector<double> nearest(n);
  tbb::parallel_for(0, n, [&](int i) {
    // Every ball holding another point holds the nearest one.
    double best = std::numeric_limits<double>::infinity();
    for (double radius = cell; best == std::numeric_limits<double>::infinity(); radius *= 2)
      grid.visit_ball(points[i], radius, [&](int j, double d2) {
        if (j != i) best = std::min(best, d2);
      });
    nearest[i] = std::sqrt(best);
  });
  std::nth_element(nearest.begin(), nearest.begin() + n / 2, nearest.end());
  return nearest[n / 2];
}

}  // namespace shapeprint
