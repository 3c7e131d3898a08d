// Scaling a shape to a unit size, so that models in arbitrary units become comparable.
#pragma once

#include <cstdint>
#include <string>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// How shapes are scaled before fingerprinting. None keeps absolute lengths (partial matching
/// of scans of one object, the paper's setting); the others make models in arbitrary units
/// comparable: the shape scaled to a unit principal-axes bounding-box diagonal, or to unit area.
enum class Normalization : std::uint8_t { None = 0, Diagonal = 1, Area = 2 };
std::string to_string(Normalization n);
/// "none", "diagonal" or "area"; throws std::invalid_argument otherwise.
Normalization normalization_from_string(const std::string& name);

/// The surface scaled as `mode` asks (a copy; None returns it unchanged). Throws InputError for a
/// shape of zero size, and for Area on a point cloud (a cloud has no triangle area).
Surface normalized(const Surface& surface, Normalization mode);

}  // namespace shapeprint
