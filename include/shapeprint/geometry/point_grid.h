// A uniform grid of cells over a point set: ball queries that visit only the cells the ball
// touches, in no particular order. Cheaper than a kd-tree when the radius is known in advance and
// the results need no sorting.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace shapeprint {

class PointGrid {
 public:
  PointGrid() = default;
  /// Indexes `points` (copied) in cells of side `cell` (> 0). The cell grows if the points span
  /// more than 2^20 cells along an axis.
  PointGrid(const std::vector<Eigen::Vector3d>& points, double cell);

  /// Calls visit(index, squared distance) for every point within `radius` of `p`.
  template <class Visit>
  void visit_ball(const Eigen::Vector3d& p, double radius, Visit&& visit) const {
    if (points_.empty()) return;
    const double r2 = radius * radius;
    Eigen::Array3i lo, hi;
    if (!cell_range(p, radius, lo, hi)) return;
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const int slot = find(pack(x, y, z));
          if (slot < 0) continue;
          for (int k = begin_[slot]; k < begin_[slot + 1]; ++k) {
            const double d2 = (sorted_[k] - p).squaredNorm();
            if (d2 <= r2) visit(order_[k], d2);
          }
        }
  }

  /// Index of the point nearest to `p` (-1 for an empty grid).
  int nearest(const Eigen::Vector3d& p) const;

  /// The min(k, size()) points nearest to `p` as (squared distance, index), nearest first (ties
  /// by index).
  void nearest_k(const Eigen::Vector3d& p, int k, std::vector<std::pair<double, int>>& out) const;

  std::size_t size() const { return points_.size(); }

 private:
  static std::uint64_t pack(int x, int y, int z) {
    return (static_cast<std::uint64_t>(x) << 42) | (static_cast<std::uint64_t>(y) << 21) |
           static_cast<std::uint64_t>(z);
  }
  /// The occupied cells a ball around `p` touches; false when it misses them all.
  bool cell_range(const Eigen::Vector3d& p, double radius, Eigen::Array3i& lo,
                  Eigen::Array3i& hi) const {
    for (int a = 0; a < 3; ++a) {
      const double from = std::floor((p[a] - radius - origin_[a]) * inverse_cell_);
      const double to = std::floor((p[a] + radius - origin_[a]) * inverse_cell_);
      if (to < 0 || from > extent_[a]) return false;
      lo[a] = from < 0 ? 0 : static_cast<int>(from);
      hi[a] = to > extent_[a] ? extent_[a] : static_cast<int>(to);
    }
    return true;
  }
  int find(std::uint64_t key) const;  // slot of the cell, or -1

  double inverse_cell_ = 1.0;
  Eigen::Array3d origin_ = Eigen::Array3d::Zero();
  Eigen::Array3i extent_ = Eigen::Array3i::Zero();  // largest occupied cell coordinate per axis
  std::vector<Eigen::Vector3d> points_;             // as given
  std::vector<Eigen::Vector3d> sorted_;             // grouped by cell
  std::vector<int> order_;                          // original index of sorted_[k]
  // Open-addressing table of the occupied cells; cell `slot` holds sorted_[begin_[slot] ..
  // begin_[slot + 1]).
  std::vector<std::uint64_t> table_keys_;
  std::vector<int> table_slots_;
  std::vector<int> begin_;
  std::uint64_t mask_ = 0;
};

/// Median over the points of the distance to their nearest other point (0 for fewer than two).
double median_neighbour_distance(const std::vector<Eigen::Vector3d>& points);

}  // namespace shapeprint
