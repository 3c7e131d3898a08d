#include "shapeprint/util/format.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <string_view>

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

namespace {

/// Terminal columns of code point `c`: 0 for combining marks, 2 for East Asian wide and
/// full-width characters and emoji, else 1.
int display_width(char32_t c) {
  if ((c >= 0x0300 && c <= 0x036F) || (c >= 0x1AB0 && c <= 0x1AFF) ||
      (c >= 0x20D0 && c <= 0x20FF) || (c >= 0xFE20 && c <= 0xFE2F) || c == 0x200D)
    return 0;
  if ((c >= 0x1100 && c <= 0x115F) || (c >= 0x2E80 && c <= 0xA4CF) ||
      (c >= 0xAC00 && c <= 0xD7A3) || (c >= 0xF900 && c <= 0xFAFF) ||
      (c >= 0xFE30 && c <= 0xFE4F) || (c >= 0xFF00 && c <= 0xFF60) ||
      (c >= 0xFFE0 && c <= 0xFFE6) || (c >= 0x1F300 && c <= 0x1F64F) ||
      (c >= 0x1F900 && c <= 0x1F9FF) || (c >= 0x20000 && c <= 0x3FFFD))
    return 2;
  return 1;
}

/// Calls `visit(bytes, width)` for each UTF-8 character of `text` until it returns false; a
/// truncated sequence at the end is dropped.
template <typename Visit>
void for_each_character(const std::string& text, Visit&& visit) {
  for (std::size_t i = 0; i < text.size();) {
    const auto lead = static_cast<unsigned char>(text[i]);
    // The sequence length from the lead byte; a stray continuation byte counts as one.
    const std::size_t length = lead < 0xC0 ? 1 : lead < 0xE0 ? 2 : lead < 0xF0 ? 3 : 4;
    if (i + length > text.size()) return;
    char32_t c = length == 1 ? lead : lead & (0x7F >> length);
    for (std::size_t k = 1; k < length; ++k)
      c = (c << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3F);
    if (!visit(std::string_view(text).substr(i, length), display_width(c))) return;
    i += length;
  }
}

}  // namespace

std::string fit_columns(const std::string& text, int columns, bool right_aligned) {
  std::string kept;
  int used = 0;
  for_each_character(text, [&](std::string_view bytes, int width) {
    if (used + width > columns) return false;
    kept += bytes;
    used += width;
    return true;
  });
  const std::string padding(static_cast<std::size_t>(columns - used), ' ');
  return right_aligned ? padding + kept : kept + padding;
}

std::string pad_columns(const std::string& text, int columns) {
  int used = 0;
  for_each_character(text, [&](std::string_view, int width) { return used += width, true; });
  return text + std::string(static_cast<std::size_t>(std::max(0, columns - used)), ' ');
}

}  // namespace shapeprint
