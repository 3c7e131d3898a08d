#include "shapeprint/plot/palette.h"

#include <cmath>

namespace shapeprint {

std::array<double, 3> categorical_colour(int index) {
  static const std::array<std::array<double, 3>, 7> first = {{{0.12, 0.47, 0.71},
                                                              {0.84, 0.15, 0.16},
                                                              {0.17, 0.63, 0.17},
                                                              {0.58, 0.40, 0.74},
                                                              {1.00, 0.50, 0.05},
                                                              {0.55, 0.34, 0.29},
                                                              {0.50, 0.50, 0.50}}};
  if (index < static_cast<int>(first.size())) return first[index];
  // HSV with s = 0.65, v = 0.8 and the hue stepped by the golden angle.
  const double hue = std::fmod(index * 0.618033988749895, 1.0) * 6.0;
  const double v = 0.8, s = 0.65, c = v * s, x = c * (1 - std::fabs(std::fmod(hue, 2.0) - 1));
  const int sector = static_cast<int>(hue);
  const double m = v - c;
  const std::array<std::array<double, 3>, 6> rgb = {
      {{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}}};
  const auto& p = rgb[sector % 6];
  return {p[0] + m, p[1] + m, p[2] + m};
}

}  // namespace shapeprint
