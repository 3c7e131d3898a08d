#include "shapeprint/alignment/aligned_overlaps.h"

#include <open3d/geometry/KDTreeFlann.h>
#include <open3d/geometry/PointCloud.h>
#include <tbb/parallel_for.h>

#include <memory>

namespace shapeprint {

std::vector<std::vector<double>> aligned_overlaps(const std::vector<Surface>& scans,
                                                  const std::vector<Eigen::Matrix4d>& to_common,
                                                  const std::vector<std::vector<int>>& components,
                                                  double voxel, double distance) {
  const std::size_t n = scans.size();
  std::vector<std::vector<double>> out(n, std::vector<double>(n, 0.0));
  std::vector<std::shared_ptr<open3d::geometry::PointCloud>> points(n);
  std::vector<open3d::geometry::PointCloud> full(n);  // the trees search these in place
  std::vector<std::unique_ptr<open3d::geometry::KDTreeFlann>> trees(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    // The points counted are downsampled, the points they are near are all of the other
    // scan's: a downsampled surface leaves gaps of up to a voxel between its points.
    full[i].points_ = transformed(scans[i].vertices, to_common[i]);
    points[i] = full[i].VoxelDownSample(voxel);
    trees[i] = std::make_unique<open3d::geometry::KDTreeFlann>(full[i]);
  });
  std::vector<std::pair<int, int>> pairs;
  for (const std::vector<int>& c : components)
    for (int i : c) {
      out[i][i] = 1.0;
      for (int j : c)
        if (i != j) pairs.push_back({i, j});
    }
  tbb::parallel_for(std::size_t{0}, pairs.size(), [&](std::size_t k) {
    const auto [i, j] = pairs[k];
    std::vector<int> index(1);
    std::vector<double> d2(1);
    std::size_t near = 0;
    for (const Eigen::Vector3d& p : points[i]->points_)
      near += trees[j]->SearchHybrid(p, distance, 1, index, d2) > 0;
    out[i][j] = points[i]->points_.empty()
                    ? 0.0
                    : static_cast<double>(near) / static_cast<double>(points[i]->points_.size());
  });
  return out;
}

}  // namespace shapeprint
