#include "shapeprint/signatures/signature_code.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "shapeprint/util/invariant_random.h"

namespace shapeprint {

std::string to_string(SignatureCode code) {
  return code == SignatureCode::Quantised ? "quantised" : "sign-projections";
}

SignatureCode signature_code_from_string(const std::string& name) {
  if (name == "quantised") return SignatureCode::Quantised;
  if (name == "sign-projections") return SignatureCode::SignProjections;
  throw std::invalid_argument("unknown signature code '" + name +
                              "' (expected quantised or sign-projections)");
}

SignProjections::SignProjections(int dimension, int bits, std::uint64_t seed)
    : directions_(bits, dimension) {
  if (bits < 1 || bits > 64 || dimension < 1)
    throw std::invalid_argument("sign projections need 1..64 bits and a positive dimension");
  // Box-Muller over our own uniform draws: std::normal_distribution differs between standard
  // libraries, and the directions must be the same wherever a fingerprint is computed.
  ElementRng rng = element_rng(seed, 0, /*purpose=*/0x5157);
  for (int j = 0; j < bits; ++j)
    for (Eigen::Index i = 0; i < dimension; ++i) {
      const double u1 = 1.0 - uniform01(rng), u2 = uniform01(rng);
      directions_(j, i) = std::sqrt(-2.0 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
    }
}

Signature SignProjections::operator()(const std::vector<double>& image) const {
  const Eigen::Map<const Eigen::VectorXd> v(image.data(), static_cast<Eigen::Index>(image.size()));
  // Centring removes the constant part every image shares (each sums to 1), which would otherwise
  // dominate the angle between images.
  const Eigen::VectorXd projections = directions_ * (v.array() - v.mean()).matrix();
  Signature packed((projections.size() + 7) / 8, 0);
  for (Eigen::Index j = 0; j < projections.size(); ++j)
    if (projections[j] > 0) packed[j / 8] |= static_cast<std::uint8_t>(1u << (j % 8));
  return packed;
}

}  // namespace shapeprint
