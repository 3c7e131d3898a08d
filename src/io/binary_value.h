// One value of a binary mesh or cloud file, read in the machine's byte order.
#pragma once

#include <cstring>

namespace shapeprint {

/// The T stored at `bytes` (no alignment needed), as a double.
template <typename T>
double binary_value(const unsigned char* bytes) {
  T value;
  std::memcpy(&value, bytes, sizeof value);
  return static_cast<double>(value);
}

}  // namespace shapeprint
