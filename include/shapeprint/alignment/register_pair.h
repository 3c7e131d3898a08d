// Verifying a likely overlap by global registration (paper, Section 5, "Automatic Scan
// Alignment"): FPFH features and RANSAC over feature matches (Open3D's registration pipeline),
// with the feature points taken from the overlap hints when there are enough of them, refined by
// point-to-plane ICP, and accepted only when enough of the smaller cloud lands on the other.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "shapeprint/alignment/free_space.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// Lengths are in voxels (multiples of voxel_size), so one set of defaults fits any scale.
struct RegistrationOptions {
  double voxel_size = 0.0;      ///< downsampling voxel, absolute; set it (e.g. 1 % of the diagonal)
  double feature_radius = 5.0;  ///< FPFH radius
  double normal_radius = 2.0;   ///< radius of normals estimated for clouds without them
  double ransac_distance = 1.5;    ///< inlier distance of RANSAC
  int ransac_iterations = 200000;  ///< RANSAC iterations at most
  double ransac_confidence = 0.999;
  double icp_distance = 1.0;  ///< correspondence distance of the ICP refinement and of fitness
  /// A pose that passes is polished by one more ICP from it, with Tukey's biweight of this width:
  /// partners further than that from the other's tangent plane get no weight. Where one scan's
  /// surface ends inside the other's, such partners lie on the wrong part and pull a plain least
  /// squares fit aside, a bias that a chain of registrations adds up (docs/alignment.md). The
  /// polished pose is kept when it passes the test too. 0: no polish.
  double polish_width = 0.25;
  /// accept: share of the source's points within icp_distance of the target ... On the bunny's
  /// 45 scan pairs every right pose fitted at least 0.354; on the virtual scan sets of 21 meshes
  /// the registrations that passed below 0.3 were all wrong (docs/alignment.md).
  double min_fitness = 0.3;
  /// ... with an inlier RMSE at most this. Surfaces laid together in a wrong pose still find
  /// partners within icp_distance, but at distances spread over the whole range (RMSE near
  /// 0.58 icp_distance); a right pose leaves only scanner noise. On the bunny scan pairs
  /// (bench/alignment --baseline) every wrong pose had >= 0.567 voxel, every right one <= 0.485.
  double max_rmse = 0.52;
  /// ... and at least this share of the inlier pairs with normals within 45 degrees.
  double min_normal_agreement = 0.8;
  /// ... and a stability (PairRegistration::stability) at least this: where the two scans can
  /// slide on each other (a cup turned about its axis) the pose is not determined, and the one
  /// ICP ends in is as likely wrong. Over the registrations tried on the 21 virtual scan sets
  /// and the bunny's 45 pairs, the cups' were at most 0.0020 (almost all wrong), every other
  /// at least 0.0113.
  double min_stability = 0.005;
  /// ... and, where the scanner positions are known, at most this share of either cloud's points
  /// in front of a surface the other's scanners saw (free_space.h). Over the registrations of
  /// the 21 virtual scan sets, right poses put at most 0.4 % there (more only onto a group that
  /// already held a wrong view); a cup's view turned 11 degrees about its axis, 6.7 % ...
  double max_free_space_violation = 0.03;
  double free_space_tolerance = 2.0;  ///< ... by more than this (voxels)
  /// An initial guess accepted with a fitness below this is also checked against RANSAC's pose.
  double confident_fitness = 0.6;
  /// Ambiguity: with an initial guess, RANSAC's pose is always found too. When both pass and
  /// they differ (by more than distinct_rotation_deg, or distinct_shift voxels at the source's
  /// centroid), the pose kept (a confident guess, else the one fitting more of the source) is
  /// refused as ambiguous when the other fits at least ambiguity_ratio of its fitness: the
  /// overlap cannot tell them apart (Refusal::Ambiguous). 0: no ambiguity test (and a confident
  /// guess skips RANSAC).
  double ambiguity_ratio = 0.9;
  double distinct_rotation_deg = 5.0;
  double distinct_shift = 3.0;
  std::size_t min_hint_points = 100;  ///< fewer hinted points: take features from the whole cloud
  int seed = 1;                       ///< RANSAC's random seed (Open3D's global generator)
};

/// Why a pose was refused: the first acceptance test it failed (None: accepted).
enum class Refusal {
  None,
  LowFitness,       ///< too little of the source lies on the target
  HighRmse,         ///< the partners are spread over the whole distance range
  NormalsDisagree,  ///< too few partners face the same way
  Unstable,         ///< the overlap does not hold the pose: the scans can slide on each other
  FreeSpace,        ///< points lie where a scanner saw empty space
  Ambiguous,        ///< a clearly different pose fits about as well
};
/// "fitness", "rmse", "normals", "unstable", "free space", "ambiguous" ("" for None).
const char* to_string(Refusal refusal);

struct PairRegistration {
  Eigen::Matrix4d source_to_target = Eigen::Matrix4d::Identity();
  double fitness = 0.0;           ///< share of the source's (downsampled) points with a partner
  double rmse = 0.0;              ///< of those partners, absolute length
  double normal_agreement = 0.0;  ///< share of the partners whose normals agree within 45 deg
  /// How firmly the partners hold the pose: the smallest over the largest eigenvalue of the
  /// point-to-plane ICP's 6 x 6 normal matrix (rotations scaled by the partners' spread). Near 0
  /// when some motion slides the source along the target (a surface of revolution, a plane).
  double stability = 0.0;
  double free_space_violation = 0.0;  ///< the largest share over the scanner views (0: none known)
  bool used_hints = false;
  bool used_guess = false;  ///< accepted from the initial guess, without RANSAC
  /// The fitness of a distinct pose that passed too (the ambiguity test), else 0.
  double alternative_fitness = 0.0;
  bool accepted = false;
  Refusal refusal = Refusal::LowFitness;  ///< None exactly when accepted
};

/// How far inside the acceptance region an accepted pose lies, in [0, 1]: the smallest margin
/// over its tests, each scaled to [0, 1] (fitness from min_fitness to 1, RMSE from max_rmse to
/// 0, normal agreement from its minimum to 1, stability from its minimum to 10 times that on a
/// log scale, free space from its maximum to 0, an alternative pose's fitness from
/// ambiguity_ratio of this one's to none). 0 for a refused pose.
double pose_confidence(const PairRegistration& r, const RegistrationOptions& o);

/// Registers `source` onto `target` (point clouds or meshes' vertices, with normals or not).
/// `source_region` / `target_region` (may be empty) flag the points in the hinted overlap.
/// With `initial_guess` (e.g. verify_overlap's motion), ICP from it is tried first and kept when
/// it passes the acceptance test with at least `confident_fitness`; otherwise, or without a
/// guess, FPFH + RANSAC as above, and the accepted pose with the larger fitness is kept. Runs
/// single-threaded inside Open3D, so the same input gives the same result on every run.
/// `source_views` / `target_views` (may be empty) say where the scanners of each cloud stood.
PairRegistration register_pair(const Surface& source, const Surface& target,
                               const std::vector<bool>& source_region,
                               const std::vector<bool>& target_region,
                               const RegistrationOptions& options,
                               const std::optional<Eigen::Matrix4d>& initial_guess = {},
                               const std::vector<ScannerView>& source_views = {},
                               const std::vector<ScannerView>& target_views = {});

/// ICP from `guess` and the acceptance test alone (no RANSAC): whether the pose passes.
PairRegistration check_guess(const Surface& source, const Surface& target,
                             const RegistrationOptions& options, const Eigen::Matrix4d& guess,
                             const std::vector<ScannerView>& source_views = {},
                             const std::vector<ScannerView>& target_views = {});

}  // namespace shapeprint
