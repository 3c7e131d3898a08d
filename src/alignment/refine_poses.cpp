#include "shapeprint/alignment/refine_poses.h"

#include <tbb/parallel_for.h>

#include <Eigen/LU>

namespace shapeprint {

namespace {

/// Every member of `members` but `left_out`, moved into the common frame, as one cloud.
Surface others_in_common_frame(const std::vector<Surface>& clouds,
                               const std::vector<Eigen::Matrix4d>& to_common,
                               const std::vector<int>& members, int left_out) {
  Surface out;
  for (int scan : members) {
    if (scan == left_out) continue;
    const Surface moved = transformed(clouds[scan], to_common[scan]);
    out.vertices.insert(out.vertices.end(), moved.vertices.begin(), moved.vertices.end());
    out.normals.insert(out.normals.end(), moved.normals.begin(), moved.normals.end());
  }
  return out;
}

}  // namespace

RefinedPoses refine_poses(const std::vector<Surface>& clouds,
                          const std::vector<Eigen::Matrix4d>& to_common,
                          const std::vector<std::vector<int>>& components,
                          const RegistrationOptions& registration,
                          const RefinementOptions& options) {
  RefinedPoses out;
  out.to_common = to_common;
  // A finer voxel, with the same correspondence distance and RMSE limit as lengths.
  RegistrationOptions fine = registration;
  fine.voxel_size *= options.voxel_scale;
  fine.icp_distance /= options.voxel_scale;
  fine.max_rmse /= options.voxel_scale;
  for (const std::vector<int>& members : components) {
    const std::size_t m = members.size();
    if (m < 3) continue;
    for (int round = 0; round < options.rounds; ++round) {
      std::vector<Eigen::Matrix4d> next(m);
      std::vector<char> passed(m, 0);
      tbb::parallel_for(std::size_t{0}, m, [&](std::size_t k) {
        const int scan = members[k];
        const PairRegistration r =
            check_guess(clouds[scan], others_in_common_frame(clouds, out.to_common, members, scan),
                        fine, out.to_common[scan]);
        passed[k] = r.accepted;
        next[k] = r.accepted ? r.source_to_target : out.to_common[scan];
      });
      // Back into the frame of the first scan, which moved too.
      const Eigen::Matrix4d first_inverse = next[0].inverse();
      for (std::size_t k = 0; k < m; ++k) {
        out.to_common[members[k]] =
            k == 0 ? Eigen::Matrix4d::Identity().eval() : (first_inverse * next[k]).eval();
        out.accepted += passed[k];
      }
      out.registrations += m;
    }
  }
  return out;
}

}  // namespace shapeprint
