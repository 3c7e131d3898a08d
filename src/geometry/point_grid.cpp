#include "shapeprint/geometry/point_grid.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "shapeprint/util/invariant_random.h"

namespace shapeprint {

PointGrid::PointGrid(const std::vector<Eigen::Vector3d>& points, double cell) : points_(points) {
  if (points_.empty()) return;
  Eigen::Array3d lo = points_[0].array(), hi = lo;
  for (const auto& p : points_) lo = lo.min(p.array()), hi = hi.max(p.array());
  constexpr double kMaxCells = 1 << 20;
  cell = std::max({cell, (hi - lo).maxCoeff() / kMaxCells, std::numeric_limits<double>::min()});
  inverse_cell_ = 1.0 / cell;
  origin_ = lo;
  extent_ = ((hi - lo) * inverse_cell_).floor().cast<int>();

  const int n = static_cast<int>(points_.size());
  std::vector<std::pair<std::uint64_t, int>> keyed(n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Array3i c =
        ((points_[i].array() - origin_) * inverse_cell_).floor().cast<int>().min(extent_);
    keyed[i] = {pack(c.x(), c.y(), c.z()), i};
  }
  std::sort(keyed.begin(), keyed.end());
  sorted_.resize(n);
  order_.resize(n);
  std::vector<std::uint64_t> cells;
  for (int k = 0; k < n; ++k) {
    sorted_[k] = points_[keyed[k].second];
    order_[k] = keyed[k].second;
    if (k == 0 || keyed[k].first != keyed[k - 1].first) {
      cells.push_back(keyed[k].first);
      begin_.push_back(k);
    }
  }
  begin_.push_back(n);
  std::size_t capacity = 16;
  while (capacity < 2 * cells.size()) capacity *= 2;
  mask_ = capacity - 1;
  table_keys_.assign(capacity, std::numeric_limits<std::uint64_t>::max());
  table_slots_.assign(capacity, -1);
  for (int s = 0; s < static_cast<int>(cells.size()); ++s) {
    std::uint64_t h = mix64(cells[s]) & mask_;
    while (table_slots_[h] >= 0) h = (h + 1) & mask_;
    table_keys_[h] = cells[s];
    table_slots_[h] = s;
  }
}

int PointGrid::find(std::uint64_t key) const {
  for (std::uint64_t h = mix64(key) & mask_;; h = (h + 1) & mask_) {
    if (table_slots_[h] < 0) return -1;
    if (table_keys_[h] == key) return table_slots_[h];
  }
}

int PointGrid::nearest(const Eigen::Vector3d& p) const {
  if (points_.empty()) return -1;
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

void PointGrid::nearest_k(const Eigen::Vector3d& p, int k,
                          std::vector<std::pair<double, int>>& out) const {
  out.clear();
  k = std::min(k, static_cast<int>(points_.size()));
  if (k <= 0) return;
  // A ball holding at least k points holds the k nearest.
  for (double radius = 1.0 / inverse_cell_; static_cast<int>(out.size()) < k; radius *= 2) {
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
  const PointGrid grid(points, (hi - lo).matrix().norm() / std::sqrt(static_cast<double>(n)));
  std::vector<double> nearest(n);
  tbb::parallel_for(0, n, [&](int i) {
    std::vector<std::pair<double, int>> two;
    grid.nearest_k(points[i], 2, two);
    nearest[i] = std::sqrt(two[0].second == i ? two[1].first : two[0].first);
  });
  std::nth_element(nearest.begin(), nearest.begin() + n / 2, nearest.end());
  return nearest[n / 2];
}

}  // namespace shapeprint
