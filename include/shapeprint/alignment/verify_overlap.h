// Geometric verification of an overlap: of the min-hash components two fingerprints agree on,
// the share whose winning shingles (centres and normals) one rigid motion carries onto each
// other (the consensus, verify_overlap), and how much of either fingerprint's shingle centres
// the best motion the matches propose lays onto the other's surface (verified_surface_overlap,
// the score `matrix --score verified` writes). Chance agreements scatter over both shapes; those
// of a true overlap move together.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "shapeprint/alignment/overlap_hints.h"
#include "shapeprint/fingerprint/fingerprint.h"

namespace shapeprint {

struct VerifyOptions {
  /// Largest distance between a moved centre of A and its match on B; <= 0: 2 delta (matched
  /// shingles of two samplings of one surface sit up to about a sample spacing apart).
  double tolerance = 0.0;
  double max_normal_angle_deg = 25.0;  ///< largest angle between a moved normal and its match
  int iterations = 2000;               ///< hypotheses drawn (pairs of matches)
  std::uint64_t seed = 1;              ///< of the draws: the result repeats
  /// Subtract what the same search finds with the correspondences shuffled (chance level).
  bool subtract_chance = false;
};

/// Inlier matches a verified motion needs: with fewer, `a_to_b` is the identity, not a pose.
constexpr std::size_t kMinMotionInliers = 3;

struct VerifiedOverlap {
  /// The consensus (what `overlap` reports as "consensus"): agreeing components won by inlier
  /// matches, less the chance level, over m, in [0, resemblance].
  double verified = 0.0;
  int inlier_components = 0;
  int chance_components = 0;                ///< the best consensus of the shuffled matches
  std::size_t inliers = 0;                  ///< inlier matched pairs (distinct shingle pairs)
  std::vector<std::size_t> inlier_matches;  ///< their indices into the matches (overlap_hints)
  std::size_t matches = 0;                  ///< matched pairs tried
  /// The motion found (a least-squares fit to the inliers), moving A's frame onto B's; the
  /// identity when fewer than 3 matches agree.
  Eigen::Matrix4d a_to_b = Eigen::Matrix4d::Identity();
  ResemblanceEstimate resemblance;
};

/// RANSAC over pairs of matches: two matched centres and the first one's normals fix a rigid
/// motion; the motion with the most inlier components wins and is refitted to its inliers. A
/// result needs 3 inlier matches, else verified = 0. Throws IncompatibleError when the
/// fingerprints cannot be compared.
VerifiedOverlap verify_overlap(const Fingerprint& a, const Fingerprint& b,
                               const VerifyOptions& options = {});

/// The same on matches already found (tolerance <= 0: 2 hints.sample_spacing).
VerifiedOverlap verify_matches(const OverlapHints& hints, const VerifyOptions& options);

/// Of verified_surface_overlap; lengths in sample spacings (delta of the fingerprints). The
/// defaults were chosen on the alignment test bed's development half (docs/alignment.md).
struct SurfaceOverlapOptions {
  int iterations = 4000;  ///< pairs of matches drawn for motion hypotheses
  int motions = 50;       ///< the best supported distinct hypotheses refined and measured
  int icp_iterations = 10;
  double icp_distance = 3.0;      ///< correspondences of the centres' ICP
  double partner_distance = 2.0;  ///< a centre's nearest centre on the other side, at most
  /// Largest distance of a centre from its partner's tangent plane: on one surface two samplings'
  /// centres lie on each other's tangent planes; a twin region of a near-symmetric object (a
  /// cup's back laid on its front) lies near, not on them.
  double plane_distance = 0.4;
  std::uint64_t seed = 1;  ///< of the draws: the result repeats
};

/// The verified overlap from which its motion is worth showing as a pose (the server's search
/// results): on the alignment test bed's development half the motion put the scan roughly on
/// the mesh for 91 % of the pairs scoring 0.5-0.8, 73 % at 0.3-0.5 and 22 % at 0.2-0.3
/// (docs/alignment.md, "When the verified motion is right").
constexpr double kTrustedMotionOverlap = 0.5;

struct SurfaceOverlap {
  /// The smaller of the two shares of either fingerprint's distinct shingle centres that lie on
  /// the other's (a partner within partner_distance, normals within 45 degrees, within
  /// plane_distance of its tangent plane) in the best motion: an estimate of the overlap, the
  /// share of the smaller side that lies on the other, in [0, 1].
  double overlap = 0.0;
  Eigen::Matrix4d a_to_b = Eigen::Matrix4d::Identity();  ///< that motion (identity when none)
  std::size_t matches = 0;  ///< pairs of winning shingles with equal signatures
  std::size_t motions = 0;  ///< distinct hypotheses measured
};

/// Whether `s` scores at least kTrustedMotionOverlap: its motion is worth taking as a pose.
inline bool trusts_motion(const SurfaceOverlap& s) { return s.overlap >= kTrustedMotionOverlap; }

/// The overlap of `a` and `b` that their shingles verify: every pair of winning shingles with the
/// same signature (in any component) proposes, with a second pair, a rigid motion (as
/// verify_overlap's RANSAC); the best supported distinct motions are refined by ICP of the
/// fingerprints' shingle centres, and the one laying most centres onto the other surface wins.
/// Needs shingle locations; throws IncompatibleError when the fingerprints cannot be compared.
SurfaceOverlap verified_surface_overlap(const Fingerprint& a, const Fingerprint& b,
                                        const SurfaceOverlapOptions& options = {});

}  // namespace shapeprint
