#include "shapeprint/alignment/refine_poses.h"

#include <tbb/parallel_for.h>

#include <Eigen/LU>

namespace shapeprint {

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
      std::vector<Surface> moved(m);
      tbb::parallel_for(std::size_t{0}, m, [&](std::size_t k) {
        moved[k] = transformed(clouds[members[k]], out.to_common[members[k]]);
      });
      std::vector<Eigen::Matrix4d> next(m);
      std::vector<char> passed(m, 0);
      tbb::parallel_for(std::size_t{0}, m, [&](std::size_t k) {
        const int scan = members[k];
        Surface others;  // every other member, in the common frame
        for (std::size_t o = 0; o < m; ++o)
          if (o != k) append_points(others, moved[o]);
        const PairRegistration r = check_guess(clouds[scan], others, fine, out.to_common[scan]);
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
