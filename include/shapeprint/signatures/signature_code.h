// Signature codes: how a spin image becomes the bit string that Rabin's scheme hashes.
//  - Quantised: every bin quantised to a few bits (the paper's Section 3). Exact: two images
//    share a code only if every bin lands on the same level, so nearly equal images often differ.
//  - SignProjections: locality-sensitive (the paper's Section 5.1; Charikar 2002). Bit j is the
//    sign of <g_j, v - mean(v)> for Gaussian directions g_j drawn from the seed, so two centred
//    images at angle theta share a bit with probability 1 - theta/pi and all b bits with
//    (1 - theta/pi)^b. (Centring on the flat-disk image instead was measured and separated
//    overlapping from non-overlapping scans worse: docs/accuracy.md.)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "shapeprint/signatures/signature.h"

namespace shapeprint {

enum class SignatureCode : std::uint8_t { Quantised = 0, SignProjections = 1 };

std::string to_string(SignatureCode code);
/// "quantised" or "sign-projections"; throws std::invalid_argument otherwise.
SignatureCode signature_code_from_string(const std::string& name);

struct SignatureCodeOptions {
  SignatureCode code = SignatureCode::Quantised;
  int projection_bits = 12;  ///< bits per signature for SignatureCode::SignProjections
  bool operator==(const SignatureCodeOptions&) const = default;
};

/// The b sign-random-projection bits of a spin image, packed little-endian into bytes.
class SignProjections {
 public:
  /// `dimension` bins per image, `bits` in [1, 64] projections drawn from `seed`.
  SignProjections(int dimension, int bits, std::uint64_t seed);

  Signature operator()(const std::vector<double>& image) const;

 private:
  Eigen::MatrixXd directions_;  // bits x dimension
};

}  // namespace shapeprint
