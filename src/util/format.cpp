#include "shapeprint/util/format.h"

#include <cstdio>

namespace shapeprint {

std::string significant(double value, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

}  // namespace shapeprint
