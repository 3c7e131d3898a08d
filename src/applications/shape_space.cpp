#include "shapeprint/applications/shape_space.h"

#include <algorithm>

#include "shapeprint/retrieval/classical_mds.h"
#include "shapeprint/util/error.h"

namespace shapeprint {

ShapeSpace embed_collection(const Collection& collection,
                            const std::vector<std::string>& excluded_labels,
                            const std::string& where) {
  for (const std::string& label : excluded_labels)
    if (std::none_of(collection.shapes.begin(), collection.shapes.end(),
                     [&](const ShapeRecord& r) { return r.label == label; }))
      throw InputError(where, "no stored shape has the label '" + label + "' to leave out");
  ShapeSpace space;
  space.m = collection.m;
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < collection.shapes.size(); ++i)
    if (std::find(excluded_labels.begin(), excluded_labels.end(), collection.shapes[i].label) ==
        excluded_labels.end()) {
      kept.push_back(i);
      space.shapes.push_back(collection.shapes[i]);
    }
  const Eigen::Index n = static_cast<Eigen::Index>(kept.size());
  if (n < 3) throw InputError(where, "an embedding needs at least 3 stored shapes");
  Eigen::MatrixXd distance(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      distance(i, j) = i == j ? 0.0 : 1.0 - collection.resemblance[kept[i]][kept[j]];
  space.xy = classical_mds(distance, 2);
  return space;
}

}  // namespace shapeprint
