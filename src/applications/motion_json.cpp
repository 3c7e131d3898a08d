#include "shapeprint/applications/motion_json.h"

namespace shapeprint {

nlohmann::json motion_to_json(const Eigen::Matrix4d& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) rows.push_back({m(i, 0), m(i, 1), m(i, 2), m(i, 3)});
  return rows;
}

}  // namespace shapeprint
