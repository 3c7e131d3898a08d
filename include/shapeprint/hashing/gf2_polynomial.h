// Arithmetic on polynomials over GF(2) of degree <= 64, for Rabin's fingerprinting scheme.
// A monic degree-k modulus x^k + r(x) is given by k and the coefficient bits of r (bit i = x^i).
#pragma once

#include <cstdint>

namespace shapeprint {

using Poly128 = unsigned __int128;  ///< a polynomial of degree < 128, bit i = coefficient of x^i

/// a * b mod (x^k + low), for a, b of degree < k; 1 <= k <= 64.
std::uint64_t gf2_mulmod(std::uint64_t a, std::uint64_t b, std::uint64_t low, int k);

/// Greatest common divisor of two polynomials.
Poly128 gf2_gcd(Poly128 a, Poly128 b);

/// Rabin's irreducibility test for x^k + low: x^(2^k) = x mod f and, for every prime q | k,
/// gcd(x^(2^(k/q)) - x, f) = 1.
bool gf2_is_irreducible(std::uint64_t low, int k);

/// The irreducible x^k + low with the smallest `low` (constant term set); deterministic.
std::uint64_t gf2_first_irreducible(int k);

}  // namespace shapeprint
