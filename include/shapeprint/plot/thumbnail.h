// One shape's picture in memory: what `serve` answers for a stored shape's thumbnail.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace shapeprint {

/// The bytes of a PNG, `size` pixels square, of `points` drawn as a contact sheet draws one cell
/// (seen along their smallest principal axis, nearer points darker). Throws std::invalid_argument
/// for a size outside [16, 2048].
std::string thumbnail_png(const std::vector<Eigen::Vector3d>& points, int size = 240);

}  // namespace shapeprint
