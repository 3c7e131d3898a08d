// Numbers in messages: lengths and areas span many orders of magnitude, so they are printed with
// significant digits (0.0196, 2.5e-07), never with a fixed count of decimals (0.000000).
#pragma once

#include <string>

namespace shapeprint {

/// `value` with `digits` significant digits, as printf's %g does.
std::string significant(double value, int digits = 6);

}  // namespace shapeprint
