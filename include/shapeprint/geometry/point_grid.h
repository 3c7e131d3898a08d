// A uniform grid of cells over a point set: ball queries that visit only the cells the ball
// touches, in no particular order. Cheaper than a kd-tree when the radius is known in advance and
// the results need no sorting.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace shapeprint {

class PointGrid {
 public:
  PointGrid() = default;
  /// Indexes `points` (copied, grouped by cell) in cells of side `cell` (> 0). The cell grows where
  /// the box of the points would need more than max(8 n, 2^15) cells, so memory stays linear.
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell);

  /// Calls visit(index, squared distance) for every point within `radius` of `p`.
  template <class Visit>
  void visit_ball(const Eigen::Vector3d& p, double radius, Visit&& visit) const {
    if (sorted_.empty()) return;
    const double r2 = radius * radius;
    Eigen::Array3i lo, hi;
    if (!cell_range(p, radius, lo, hi)) return;
    // Cells are numbered z fastest, so each (x, y) column of the range is one run of points. The
    // points of a run inside the ball are listed first and visited after, in the same order:
    // whether a point is inside is close to a coin toss, and a branch on it is mispredicted often.
    constexpr int kChunk = 32;
    int inside[kChunk];
    double distances[kChunk];
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y) {
        const std::size_t column = (static_cast<std::size_t>(x) * cells_[1] + y) * cells_[2];
        const int last = begin_[column + hi.z() + 1];
        for (int from = begin_[column + lo.z()]; from < last; from += kChunk) {
          const int to = std::min(last, from + kChunk);
          int count = 0;
          for (int k = from; k < to; ++k) {
            const double d2 = (sorted_[k] - p).squaredNorm();
            inside[count] = k;
            distances[count] = d2;
            count += d2 <= r2;
          }
          for (int c = 0; c < count; ++c) visit(order_[inside[c]], distances[c]);
        }
      }
  }

  /// Index of the point nearest to `p` (-1 for an empty grid).
  int nearest(const Eigen::Vector3d& p) const;

  /// The min(k, size()) points nearest to `p` as (squared distance, index), nearest first (ties
  /// by index). The search starts with a ball of `start_radius` (<= 0: one cell) and doubles it
  /// until it holds k points, so a good guess saves passes.
  void nearest_k(const Eigen::Vector3d& p, int k, std::vector<std::pair<double, int>>& out,
                 double start_radius = 0) const;

  std::size_t size() const { return sorted_.size(); }

 private:
  /// The cells a ball around `p` touches; false when it misses the grid.
  bool cell_range(const Eigen::Vector3d& p, double radius, Eigen::Array3i& lo,
                  Eigen::Array3i& hi) const {
    for (int a = 0; a < 3; ++a) {
      const double from = std::floor((p[a] - radius - origin_[a]) * inverse_cell_);
      const double to = std::floor((p[a] + radius - origin_[a]) * inverse_cell_);
      if (to < 0 || from >= cells_[a]) return false;
      lo[a] = from < 0 ? 0 : static_cast<int>(from);
      hi[a] = to >= cells_[a] ? cells_[a] - 1 : static_cast<int>(to);
    }
    return true;
  }

  double inverse_cell_ = 1.0;
  Eigen::Array3d origin_ = Eigen::Array3d::Zero();
  Eigen::Array3i cells_ = Eigen::Array3i::Zero();  // cells per axis
  std::vector<Eigen::Vector3d> sorted_;            // grouped by cell
  std::vector<int> order_;                         // original index of sorted_[k]
  std::vector<int> begin_;  // cell c holds sorted_[begin_[c] .. begin_[c + 1])
};

/// Median over the points of the distance to their nearest other point (0 for fewer than two).
double median_neighbour_distance(const std::vector<Eigen::Vector3d>& points);

}  // namespace shapeprint
