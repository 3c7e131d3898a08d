// FNV-1a 64: the checksum of .fp files and stored shape rows (catches corruption, not tampering).
#pragma once

#include <cstdint>
#include <string>

namespace shapeprint {

/// FNV-1a 64 of the first `length` bytes, continuing from `h` (to cover several strings).
inline std::uint64_t fnv1a64(const std::string& bytes, std::size_t length,
                             std::uint64_t h = 0xcbf29ce484222325ULL) {
  for (std::size_t i = 0; i < length; ++i) {
    h ^= static_cast<std::uint8_t>(bytes[i]);
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace shapeprint
