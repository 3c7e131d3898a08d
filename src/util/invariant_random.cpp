#include "shapeprint/util/invariant_random.h"

#include <algorithm>
#include <cmath>

namespace shapeprint {

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t hash_combine(std::uint64_t seed, std::uint64_t value) {
  return mix64(seed ^ mix64(value));
}

ElementRng element_rng(std::uint64_t seed, std::uint64_t element_key, std::uint64_t purpose) {
  return ElementRng(hash_combine(hash_combine(seed, element_key), purpose));
}

double uniform01(ElementRng& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

}  // namespace shapeprint
