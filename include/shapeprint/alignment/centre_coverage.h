// How much of one fingerprint a motion lays on another: the test that a motion fitted to a few
// matched shingles is the whole shapes' (a copy's, a variant's), not a chance fit of a few places.
#pragma once

#include <Eigen/Core>

#include "shapeprint/fingerprint/fingerprint.h"

namespace shapeprint {

/// The share of `a`'s distinct entry centres (one per winning shingle) that `a_to_b` (4 x 4,
/// x_b = a_to_b x_a) lays within `tolerance` of one of `b`'s: about 1 when a is b moved or
/// re-sampled (the centres are spread over the whole surface, a few sample spacings apart), the
/// share of a inside b when a is a part of b, and low for a chance motion between unrelated
/// shapes. 0 for a fingerprint without entries.
double centre_coverage(const Fingerprint& a, const Fingerprint& b, const Eigen::Matrix4d& a_to_b,
                       double tolerance);

}  // namespace shapeprint
