// Automatic scan alignment (paper, Section 5 and Figure 7): fingerprints say which scans
// probably overlap, so an expensive global registration is tried only where it is likely to
// succeed. All pairs go into a max-heap keyed first by the fitness of their consensus motion
// after ICP, when that pose passes the acceptance test, then by their verified overlap
// (verify_overlap.h; ties by resemblance); the best pair is registered (register_pair, starting
// from the consensus motion, else with features from its overlap hints); on success the two groups
// merge, the merged fingerprint is the element-wise minimum of theirs (min-hash of the union,
// keeping each winner's multiplicity and shingle location moved into the merged frame), and only
// the heap entries of the merged group are recomputed. When two groups fail to merge, the pairs of
// their single scans join the heap, since one well-overlapping scan pair can join what the groups'
// union could not. It stops when the heap is empty or the registration budget is spent; then
// every scan is registered again onto the rest of its component (refine_poses.h).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "shapeprint/alignment/aligned_overlaps.h"
#include "shapeprint/alignment/refine_poses.h"
#include "shapeprint/alignment/register_pair.h"
#include "shapeprint/fingerprint/fingerprint.h"
#include "shapeprint/geometry/surface.h"

namespace shapeprint {

struct AlignmentOptions {
  RegistrationOptions registration;
  /// Points within this of a matched shingle centre form the hinted overlap; 0 = the
  /// fingerprints' rho (a matched centre stands for its whole shingle).
  double hint_radius = 0.0;
  /// Pairs are never tried when the smaller side's shingles are estimated to lie in the
  /// larger's less than this (containment_estimate from the resemblance and the shingle counts;
  /// at least the resemblance): they would rarely verify. Containment rather than resemblance,
  /// since a scan's resemblance with a group shrinks as the group grows.
  double min_resemblance = 0.01;
  /// Registrations tried at most; 0: default_registration_budget(n) for n scans.
  int max_registrations = 0;
  /// Start each registration from the consensus motion of the pair's matched shingles (when at
  /// least 3 agree; verify_overlap.h) before falling back to FPFH + RANSAC.
  bool start_from_verified = true;
  /// Rank candidate pairs by how well their consensus motion fits after ICP when it passes the
  /// acceptance test (register_pair.h: check_guess), before the score below: on self-similar
  /// shapes the fingerprints rank a front and a back view as high as two neighbouring ones.
  /// Costs one ICP per candidate pair (reported as guess_checks).
  bool check_guesses = true;
  /// Rank candidate pairs (after the checked fitness) by their verified overlap
  /// (verify_overlap.h: verified_surface_overlap, 30-60 ms a pair), else by their consensus
  /// (under 1 ms). Its own motion is not used as a start: on cups it is often a better-fitting
  /// pose turned about the axis (docs/alignment.md, "Ranked by the verified overlap").
  bool rank_by_verified_overlap = true;
  /// At the end, each scan of a component is registered again onto all the others
  /// (refine_poses.h), so every overlap decides the poses, not only the registrations that
  /// joined them. Not counted in the budget.
  RefinementOptions refinement;
  /// Once a registration has laid two groups together with the shape fitting (enough partners,
  /// normals agreeing) and was refused only because the surfaces meet too loosely (RMSE) or
  /// a scanner saw empty space there, no later join of groups holding any two of their scans
  /// across them is tried, in that pose or another: a pair whose overlap misled one
  /// registration has no pose the alignment can trust, and a second try that passes by a hair,
  /// from fewer scans, is how wrong poses got in (docs/alignment.md, "Refused before"). Such
  /// joins are not registered at all, so they cost no budget.
  bool remember_refusals = true;
};

/// One global registration tried.
struct RegistrationAttempt {
  std::vector<int> source_scans, target_scans;  ///< the two groups
  int source_scan = -1, target_scan = -1;       ///< the scans registered, when not the whole groups
  double resemblance = 0.0;                     ///< of the fingerprints compared
  double consensus = 0.0;                       ///< their consensus (verify_overlap.h)
  double verified = 0.0;                        ///< their verified overlap (verify_overlap.h)
  std::size_t hints = 0;                        ///< matched shingle pairs
  PairRegistration result;
  double confidence = 0.0;  ///< pose_confidence of the result (0: refused)
};

struct ScanAlignment {
  /// Per scan: the rigid motion into the frame of the first (lowest-index) scan of its component.
  std::vector<Eigen::Matrix4d> to_common;
  std::vector<std::vector<int>> components;  ///< scan indices, each sorted; singletons included
  /// Per scan: the smallest pose_confidence of the joins that placed it (its group's merges);
  /// 0 for a scan alone.
  std::vector<double> confidence;
  std::vector<RegistrationAttempt> attempts;  ///< in the order tried
  std::size_t guess_checks = 0;               ///< ICP checks of candidates' verified motions
  std::size_t refinement_registrations = 0;   ///< ICP runs of the joint refinement
  std::size_t refined_poses = 0;              ///< of those, the poses that passed and were taken
  /// overlaps[i][j]: the share of scan i on scan j in the poses found, within the ICP distance
  /// (aligned_overlaps.h); 0 across components.
  std::vector<std::vector<double>> overlaps;
};

/// `fingerprints[i]` is scan i's, all comparable. Calls `on_attempt` (if set) after each
/// registration. Throws std::invalid_argument for fewer than two scans or mismatched inputs.
ScanAlignment align_scans(const std::vector<Surface>& scans,
                          const std::vector<Fingerprint>& fingerprints,
                          const AlignmentOptions& options,
                          const std::function<void(const RegistrationAttempt&)>& on_attempt = {});

/// floor(1.5 (n - 1)) for n scans: n - 1 joins, and half as many again for refusals.
int default_registration_budget(std::size_t scans);

/// The element-wise minimum of two comparable fingerprints (by permutation rank), `b`'s shingle
/// locations moved by `b_to_a` into `a`'s frame: an estimate of the union's fingerprint.
Fingerprint merge_fingerprints(const Fingerprint& a, const Fingerprint& b,
                               const Eigen::Matrix4d& b_to_a);

}  // namespace shapeprint
