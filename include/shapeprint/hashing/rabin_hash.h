// Hashing: Rabin's fingerprint of a bit string — the string read as a polynomial over GF(2),
// reduced modulo an irreducible polynomial of degree k — computed a byte at a time from a table.
#pragma once

#include <array>
#include <cstdint>
#include <span>

namespace shapeprint {

/// Rabin's scheme: k-bit hashes modulo x^k + polynomial.
struct RabinOptions {
  int bits = 64;                 ///< k, in [8, 64]
  std::uint64_t polynomial = 0;  ///< coefficients below x^k; 0 = the first irreducible of degree k
  bool operator==(const RabinOptions&) const = default;
};

class RabinHash {
 public:
  /// Uses the irreducible polynomial x^k + low; `low == 0` picks gf2_first_irreducible(k).
  /// 8 <= k <= 64. Throws std::invalid_argument if the polynomial is reducible.
  explicit RabinHash(int k = 64, std::uint64_t low = 0);

  int bits() const { return k_; }
  std::uint64_t polynomial() const { return low_; }  ///< coefficients below x^k

  /// The k-bit hash of `bytes` (bit j of byte i is coefficient x^(8(n-1-i)+j) below a leading 1,
  /// so strings of different length never collide merely by leading zeros).
  std::uint64_t operator()(std::span<const std::uint8_t> bytes) const;

 private:
  int k_;
  std::uint64_t low_;
  std::uint64_t mask_;
  std::array<std::uint64_t, 256> table_;  // (t * x^k) mod f for every byte t
};

}  // namespace shapeprint
