// Deterministic random numbers keyed by geometry instead of by element index, so that
// reordering a file's vertices or faces (or moving the shape) does not change the draws.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>

namespace shapeprint {

/// SplitMix64 finaliser: a fast, well-mixing 64-bit hash step.
std::uint64_t mix64(std::uint64_t x);

/// Combines `value` into the running hash `seed`.
std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t value);

/// A rigid-invariant key from lengths (sorted, then quantised to `quantum`). Shapes differing
/// only by a rigid motion give the same lengths up to rounding, hence the same key (except for the
/// rare length within rounding error of a quantisation boundary).
std::uint64_t length_key(std::array<double, 3> lengths, double quantum);

/// Generator for the draws that belong to one geometric element.
using ElementRng = std::mt19937_64;
ElementRng element_rng(std::uint64_t seed, std::uint64_t element_key, std::uint64_t purpose);

/// Uniform double in [0, 1).
double uniform01(ElementRng& rng);

/// Rounds `x >= 0` to floor(x) or floor(x)+1 with probability frac(x): unbiased.
int stochastic_round(double x, ElementRng& rng);

}  // namespace shapeprint
