// Text for people: numbers in messages — lengths and areas span many orders of magnitude, so
// they are printed with significant digits (0.0196, 2.5e-07), never with a fixed count of
// decimals (0.000000) — and names fitted to table columns.
#pragma once

#include <string>

namespace shapeprint {

/// `value` with `digits` significant digits, as printf's %g does.
std::string significant(double value, int digits = 6);

/// The shortest text that reads back as exactly `value` (0.0227, not 0.022700000000000001): for
/// messages that compare two values, which must never print alike when they differ.
std::string shortest(double value);

/// `text` (UTF-8) cut at a character boundary to at most `columns` terminal columns (East Asian
/// wide characters take two, combining marks none) and padded with spaces to exactly `columns`
/// (on the right, or on the left when `right_aligned`): for names in text tables.
std::string fit_columns(const std::string& text, int columns, bool right_aligned = false);

/// `text` padded with spaces on the right to at least `columns` terminal columns, never cut.
std::string pad_columns(const std::string& text, int columns);

}  // namespace shapeprint
