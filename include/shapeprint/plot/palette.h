// Colours for categories in pictures: seven well-separated ones, then hues a golden angle apart.
#pragma once

#include <array>

namespace shapeprint {

/// RGB in [0, 1] for category `index` (>= 0).
std::array<double, 3> categorical_colour(int index);

}  // namespace shapeprint
