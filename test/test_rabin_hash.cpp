#include <gtest/gtest.h>

#include <random>
#include <unordered_set>
#include <vector>

#include "shapeprint/hashing/gf2_polynomial.h"
#include "shapeprint/hashing/rabin_hash.h"

using namespace shapeprint;

namespace {

/// Reference: the string as a polynomial (a leading 1, then the bits, most significant byte
/// first) reduced bit by bit, without tables.
std::uint64_t bitwise_rabin(const std::vector<std::uint8_t>& bytes, std::uint64_t low, int k) {
  const std::uint64_t top = std::uint64_t{1} << (k - 1);
  const std::uint64_t mask = k == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << k) - 1;
  std::uint64_t r = 1;
  for (std::uint8_t byte : bytes)
    for (int bit = 7; bit >= 0; --bit) {
      bool carry = r & top;
      r = ((r << 1) & mask) | ((byte >> bit) & 1);
      if (carry) r ^= low;
    }
  return r;
}

std::vector<std::uint8_t> random_bytes(std::mt19937_64& rng, std::size_t n) {
  std::vector<std::uint8_t> out(n);
  for (auto& b : out) b = static_cast<std::uint8_t>(rng());
  return out;
}

}  // namespace

TEST(Gf2Polynomial, CountsIrreduciblesOfDegreeEight) {
  // There are exactly 30 monic irreducible polynomials of degree 8 over GF(2) (Gauss' formula).
  int count = 0;
  for (std::uint64_t low = 0; low < 256; ++low) count += gf2_is_irreducible(low, 8);
  EXPECT_EQ(count, 30);
}

TEST(Gf2Polynomial, KnownFactorisationsAreReducible) {
  EXPECT_FALSE(gf2_is_irreducible(0x1, 64));        // x^64 + 1 = (x + 1)^64
  EXPECT_FALSE(gf2_is_irreducible(0x0, 64));        // divisible by x
  EXPECT_TRUE(gf2_is_irreducible(0x3, 2 - 1 + 1));  // x^2 + x + 1
  EXPECT_FALSE(gf2_is_irreducible(0x1, 2));         // x^2 + 1 = (x + 1)^2
}

TEST(RabinHash, DefaultPolynomialIsIrreducible) {
  RabinHash h;
  EXPECT_EQ(h.bits(), 64);
  EXPECT_TRUE(gf2_is_irreducible(h.polynomial(), 64));
  EXPECT_EQ(h.polynomial(), 0x1bu);  // x^64 + x^4 + x^3 + x + 1, the first irreducible
}

TEST(RabinHash, RejectsReduciblePolynomial) {
  EXPECT_THROW(RabinHash(64, 0x1), std::invalid_argument);
}

TEST(RabinHash, TableDrivenEqualsBitwiseReference) {
  std::mt19937_64 rng(3);
  for (int k : {8, 16, 31, 64}) {
    RabinHash h(k);
    for (int trial = 0; trial < 200; ++trial) {
      auto s = random_bytes(rng, 1 + rng() % 40);
      EXPECT_EQ(h(s), bitwise_rabin(s, h.polynomial(), k)) << "k = " << k;
    }
  }
}

TEST(RabinHash, EqualStringsHashEqualAndLengthMatters) {
  RabinHash h;
  std::vector<std::uint8_t> a{1, 2, 3, 4}, b{1, 2, 3, 4};
  EXPECT_EQ(h(a), h(b));
  EXPECT_NE(h(std::vector<std::uint8_t>{0}), h(std::vector<std::uint8_t>{0, 0}));
}

TEST(RabinHash, HashIsLinearOverGf2) {
  // Rabin fingerprints are linear: h(a ^ b) = h(a) ^ h(b) ^ h(0...0) for equal lengths.
  RabinHash h;
  std::mt19937_64 rng(5);
  auto a = random_bytes(rng, 16), b = random_bytes(rng, 16);
  std::vector<std::uint8_t> x(16), zero(16, 0);
  for (int i = 0; i < 16; ++i) x[i] = a[i] ^ b[i];
  EXPECT_EQ(h(x), h(a) ^ h(b) ^ h(zero));
}

TEST(RabinHash, CollisionRateOnRandomStrings) {
  std::mt19937_64 rng(11);
  // k = 64: 200k distinct random 16-byte strings should not collide at all.
  {
    RabinHash h(64);
    std::unordered_set<std::uint64_t> seen;
    for (int i = 0; i < 200000; ++i) seen.insert(h(random_bytes(rng, 16)));
    EXPECT_EQ(seen.size(), 200000u);
  }
  // k = 16: n strings give about n(n-1)/2 / 2^16 colliding pairs; n = 3000 -> 68.6 expected.
  {
    RabinHash h(16);
    std::unordered_map<std::uint64_t, int> buckets;
    const int n = 3000;
    for (int i = 0; i < n; ++i) ++buckets[h(random_bytes(rng, 16))];
    long pairs = 0;
    for (const auto& [value, c] : buckets) pairs += static_cast<long>(c) * (c - 1) / 2;
    const double expected = n * (n - 1) / 2.0 / 65536.0;
    EXPECT_GT(pairs, expected - 4 * std::sqrt(expected));
    EXPECT_LT(pairs, expected + 4 * std::sqrt(expected));
  }
}
