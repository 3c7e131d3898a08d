// Deterministic random numbers keyed by geometry instead of by element index, so that
// reordering a file's vertices or faces (or moving the shape) does not change the draws.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace shapeprint {

/// SplitMix64 finaliser: a fast, well-mixing 64-bit hash step.
std::uint64_t mix64(std::uint64_t x);

/// Combines `value` into the running hash `seed`.
std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t value);

/// Generator for the draws that belong to one geometric element.
using ElementRng = std::mt19937_64;
ElementRng element_rng(std::uint64_t seed, std::uint64_t element_key, std::uint64_t purpose);

/// Uniform double in [0, 1).
double uniform01(ElementRng& rng);

}  // namespace shapeprint
