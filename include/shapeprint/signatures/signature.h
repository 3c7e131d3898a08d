// A signature: the bit string a spin image becomes (signature_code.h says how), which Rabin's
// scheme then hashes. Two shingles match when their signatures are equal.
#pragma once

#include <cstdint>
#include <vector>

namespace shapeprint {

/// Packed little-endian bits; the length is fixed by the signature parameters.
using Signature = std::vector<std::uint8_t>;

}  // namespace shapeprint
