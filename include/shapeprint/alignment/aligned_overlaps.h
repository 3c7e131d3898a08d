// How much each pair of aligned scans overlaps, measured on their points in the poses the
// alignment found: what a registration pipeline wants to know once the scans are in one frame,
// and a better ranking of overlapping pairs than any score of two fingerprints (docs/accuracy.md).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// overlaps[i][j]: the share of scan i's points (downsampled to `voxel`) that lie within
/// `distance` of a point of scan j (all of them), both moved by `to_common`; 0 for scans in
/// different `components` (their relative pose is unknown), 1 on the diagonal.
std::vector<std::vector<double>> aligned_overlaps(const std::vector<Surface>& scans,
                                                  const std::vector<Eigen::Matrix4d>& to_common,
                                                  const std::vector<std::vector<int>>& components,
                                                  double voxel, double distance);

}  // namespace shapeprint
