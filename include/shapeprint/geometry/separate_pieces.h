// The separate pieces of a mesh: what a print plate of several copies, or a model saved beside
// another in one file, is made of.
#pragma once

#include <vector>

#include "shapeprint/geometry/surface.h"

namespace shapeprint {

/// The connected pieces of `mesh` (triangles joined through shared edges) that each hold at
/// least `min_area_share` of its area, largest first (equal areas by first triangle), at most
/// `max_pieces` of them, each named "<mesh name> piece <k>". Empty for a point cloud and when
/// fewer than two pieces qualify: a mesh in one piece, or one with specks, has nothing to tell
/// apart.
std::vector<Surface> separate_pieces(const Surface& mesh, double min_area_share, int max_pieces);

}  // namespace shapeprint
