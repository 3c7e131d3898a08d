// Numbers in messages: lengths and areas span many orders of magnitude, so they are printed with
// significant digits (0.0196, 2.5e-07), never with a fixed count of decimals (0.000000).
#pragma once

#include <string>

namespace shapeprint {

/// `value` with `digits` significant digits, as printf's %g does.
std::string significant(double value, int digits = 6);

/// The shortest text that reads back as exactly `value` (0.0227, not 0.022700000000000001): for
/// messages that compare two values, which must never print alike when they differ.
std::string shortest(double value);

}  // namespace shapeprint
