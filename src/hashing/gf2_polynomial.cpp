#include "shapeprint/hashing/gf2_polynomial.h"

#include <stdexcept>

namespace shapeprint {
namespace {

std::uint64_t mask_of(int k) { return k == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << k) - 1; }

int degree(Poly128 p) {
  int d = -1;
  for (int i = 0; i < 128; ++i)
    if ((p >> i) & 1) d = i;
  return d;
}

/// x^(2^e) mod f by e repeated squarings of x.
std::uint64_t x_power_two_power(int e, std::uint64_t low, int k) {
  std::uint64_t r = k == 1 ? low : 2;  // x mod f (x itself when k > 1)
  for (int i = 0; i < e; ++i) r = gf2_mulmod(r, r, low, k);
  return r;
}

}  // namespace

std::uint64_t gf2_mulmod(std::uint64_t a, std::uint64_t b, std::uint64_t low, int k) {
  const std::uint64_t mask = mask_of(k);
  const std::uint64_t top = std::uint64_t{1} << (k - 1);
  std::uint64_t result = 0;
  for (int i = k - 1; i >= 0; --i) {
    const bool carry = result & top;  // result * x overflows into x^k = low (mod f)
    result = (result << 1) & mask;
    if (carry) result ^= low;
    if ((b >> i) & 1) result ^= a;
  }
  return result;
}

Poly128 gf2_gcd(Poly128 a, Poly128 b) {
  while (b != 0) {
    int db = degree(b);
    while (a != 0 && degree(a) >= db) a ^= b << (degree(a) - db);
    Poly128 t = a;
    a = b;
    b = t;
  }
  return a;
}

bool gf2_is_irreducible(std::uint64_t low, int k) {
  if (k < 1 || k > 64) throw std::invalid_argument("polynomial degree must be in 1..64");
  if ((low & 1) == 0) return false;  // divisible by x
  const std::uint64_t x = k == 1 ? low : 2;
  if (x_power_two_power(k, low, k) != x) return false;
  const Poly128 f = (Poly128{1} << k) | low;
  int n = k;
  for (int q = 2; q <= n; ++q) {
    if (n % q != 0) continue;
    while (n % q == 0) n /= q;
    const std::uint64_t h = x_power_two_power(k / q, low, k) ^ x;
    if (gf2_gcd(f, h) != 1) return false;
  }
  return true;
}

std::uint64_t gf2_first_irreducible(int k) {
  for (std::uint64_t low = 1;; low += 2)
    if (gf2_is_irreducible(low, k)) return low;
}

}  // namespace shapeprint
