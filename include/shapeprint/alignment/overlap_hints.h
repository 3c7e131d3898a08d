// Overlap hints (paper, Section 5 and Figure 8): the min-hash components on which two
// fingerprints agree were won by shingles that share a signature, so their centres mark where
// the two shapes probably overlap — found without aligning anything.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "shapeprint/fingerprint/resemblance.h"

namespace shapeprint {

/// One agreeing component: the winning shingle of each fingerprint.
struct MatchedShingle {
  std::uint32_t shingle_a = 0, shingle_b = 0;          ///< sample indices on each shape
  Eigen::Vector3f centre_a = Eigen::Vector3f::Zero(),  ///< in each shape's own frame
      centre_b = Eigen::Vector3f::Zero();
  Eigen::Vector3f normal_a = Eigen::Vector3f::Zero(), normal_b = Eigen::Vector3f::Zero();
  std::uint32_t components = 1;  ///< agreeing min-hash components this pair won
};

struct OverlapHints {
  ResemblanceEstimate resemblance;
  std::vector<MatchedShingle> matches;  ///< one per distinct pair of winning shingles
  double sample_spacing = 0.0;          ///< delta of the fingerprints compared
};

/// Throws IncompatibleError when the fingerprints cannot be compared.
OverlapHints overlap_hints(const Fingerprint& a, const Fingerprint& b);

/// The largest set of matches found (greedily, from the best-supported one) whose centres keep
/// their mutual distances: | |a_i - a_j| - |b_i - b_j| | <= tolerance for every two of them.
/// Chance matches scatter over both shapes and rarely fit one rigid motion, so this keeps the
/// matches of the true overlap (a geometric-consistency filter, as in geometric hashing).
std::vector<MatchedShingle> consistent_matches(const std::vector<MatchedShingle>& matches,
                                               double tolerance);

/// The shingle centres of `matches` on shape A (`side_a`) or on shape B, in that shape's frame.
std::vector<Eigen::Vector3d> matched_centres(const std::vector<MatchedShingle>& matches,
                                             bool side_a);

}  // namespace shapeprint
