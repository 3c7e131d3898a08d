#include "shapeprint/hashing/rabin_hash.h"

#include <stdexcept>
#include <string>

#include "shapeprint/hashing/gf2_polynomial.h"

namespace shapeprint {

RabinHash::RabinHash(int k, std::uint64_t low) : k_(k) {
  if (k < 8 || k > 64) throw std::invalid_argument("Rabin hash bits k must be in 8..64");
  low_ = low != 0 ? low : gf2_first_irreducible(k);
  if (!gf2_is_irreducible(low_, k))
    throw std::invalid_argument("Rabin polynomial of degree " + std::to_string(k) +
                                " is reducible");
  mask_ = k == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << k) - 1;
  for (std::uint64_t t = 0; t < 256; ++t) table_[t] = gf2_mulmod(t, low_, low_, k);
}

std::uint64_t RabinHash::operator()(std::span<const std::uint8_t> bytes) const {
  std::uint64_t state = 1;
  for (std::uint8_t byte : bytes) {
    const std::uint64_t top = state >> (k_ - 8);
    state = (((state << 8) & mask_) | byte) ^ table_[top];
  }
  return state;
}

}  // namespace shapeprint
