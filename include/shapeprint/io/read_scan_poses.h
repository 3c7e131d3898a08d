// Scan poses from a Stanford-style .conf file: lines "bmesh <file> tx ty tz qx qy qz qw" give
// each scan's rigid motion into the common frame (the bunny scans' ground truth).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace shapeprint {

struct ScanPose {
  std::string file;            ///< as written in the .conf (relative to its folder)
  Eigen::Isometry3d to_world;  ///< p_world = to_world * p_scan
};

/// The poses in file order. Stanford's convention: p_world = R(q)^T p + t, R(q) the rotation of
/// the unit quaternion (x, y, z, w). Other lines ("camera ...") are ignored. Throws InputError for
/// a missing file, a malformed bmesh line or a file with no bmesh lines.
std::vector<ScanPose> read_scan_poses(const std::string& path);

}  // namespace shapeprint
