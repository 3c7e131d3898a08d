#include "shapeprint/util/format.h"

#include <charconv>
#include <cstdio>

namespace shapeprint {

std::string significant(double value, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string shortest(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : significant(value, 17);
}

}  // namespace shapeprint
