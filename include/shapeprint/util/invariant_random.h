// Deterministic random numbers keyed by geometry instead of by element index, so that
// reordering a file's vertices or faces (or moving the shape) does not change the draws.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace shapeprint {

/// SplitMix64 finaliser: a fast, well-mixing 64-bit hash step.
std::uint64_t mix64(std::uint64_t x);

/// Combines `value` into the running hash `seed`.
std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t value);

/// Generator for the draws that belong to one geometric element: a SplitMix64 stream, cheap to
/// start (one is started per quadrature point) and a UniformRandomBitGenerator.
class ElementRng {
 public:
  using result_type = std::uint64_t;
  explicit ElementRng(std::uint64_t state) : state_(state) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() { return mix64(state_ += 0x9e3779b97f4a7c15ULL); }

 private:
  std::uint64_t state_;
};
ElementRng element_rng(std::uint64_t seed, std::uint64_t element_key, std::uint64_t purpose);

/// Uniform double in [0, 1).
double uniform01(ElementRng& rng);

}  // namespace shapeprint
