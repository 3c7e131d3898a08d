// Rigid motions in the JSON that front ends print: a 4 x 4 matrix as four rows of four numbers.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace shapeprint {

/// [[m00, m01, m02, m03], ..., [m30, m31, m32, m33]].
nlohmann::json motion_to_json(const Eigen::Matrix4d& motion);

}  // namespace shapeprint
