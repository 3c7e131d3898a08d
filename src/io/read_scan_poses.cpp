#include "shapeprint/io/read_scan_poses.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "shapeprint/util/error.h"

namespace shapeprint {

std::vector<ScanPose> read_scan_poses(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "cannot open the scan pose file");
  std::vector<ScanPose> poses;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::istringstream fields(line);
    std::string keyword;
    if (!(fields >> keyword) || keyword != "bmesh") continue;
    ScanPose pose;
    double t[3], q[4];
    if (!(fields >> pose.file >> t[0] >> t[1] >> t[2] >> q[0] >> q[1] >> q[2] >> q[3]))
      throw InputError(
          path, "line " + std::to_string(number) + ": expected 'bmesh FILE tx ty tz qx qy qz qw'");
    Eigen::Quaterniond rotation(q[3], q[0], q[1], q[2]);
    if (!std::isfinite(rotation.norm()) || rotation.norm() < 1e-9)
      throw InputError(path, "line " + std::to_string(number) + ": invalid quaternion");
    rotation.normalize();
    pose.to_world = Eigen::Isometry3d::Identity();
    pose.to_world.linear() = rotation.toRotationMatrix().transpose();
    pose.to_world.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
    poses.push_back(pose);
  }
  if (poses.empty()) throw InputError(path, "no 'bmesh' lines (not a scan pose file)");
  return poses;
}

}  // namespace shapeprint
