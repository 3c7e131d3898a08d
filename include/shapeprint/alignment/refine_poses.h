// Joint refinement of aligned scans (multiview ICP): the registrations that joined a component
// form a tree, and their small errors add up along it, so a scan far down the tree can sit a
// fraction of a degree off the ones it overlaps but was never registered with. Each scan is
// registered once more, by ICP from its current pose, onto all the other scans of its component
// at theirs; every scan moves at once (a Jacobi step, so the order of the scans does not
// matter), and the step is repeated.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

struct RefinementOptions {
  int rounds = 2;  ///< Jacobi steps; 0 leaves the poses as they are
  /// The ICP's voxel as a share of the registration's: the poses are close already, so finer
  /// points pay (the bunny's worst error 0.43 -> 0.37 degrees at 0.5, the virtual sets' lower
  /// on 15 of 19). Correspondence distance and RMSE limit stay the same lengths.
  double voxel_scale = 0.5;
};

struct RefinedPoses {
  std::vector<Eigen::Matrix4d> to_common;  ///< per scan, into the frame of its component's first
  std::size_t registrations = 0;           ///< ICP runs, one per scan of a component and round
  std::size_t accepted = 0;                ///< of those, the poses that passed and were taken
};

/// `clouds` are the scans as points with outward normals (as_oriented_cloud); `to_common` and
/// `components` (sorted scan indices) as align_scans gives them. A scan takes its new pose only
/// when it passes `registration`'s acceptance test (at the finer voxel, without the free-space
/// part; check_guess);
/// components of fewer than three scans are left as they are (their one registration already
/// is the ICP of the pair). Deterministic: each ICP runs on one thread, into a fixed slot.
RefinedPoses refine_poses(const std::vector<Surface>& clouds,
                          const std::vector<Eigen::Matrix4d>& to_common,
                          const std::vector<std::vector<int>>& components,
                          const RegistrationOptions& registration,
                          const RefinementOptions& options = {});

}  // namespace shapeprint
