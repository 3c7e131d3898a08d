// The shape space of a collection (paper, Figure 10): classical MDS to two dimensions of the
// distances 1 - r between every pair of stored shapes.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "shapeprint/applications/shape_store.h"

namespace shapeprint {

struct ShapeSpace {
  std::vector<ShapeRecord> shapes;  ///< those embedded, in the collection's order
  Eigen::MatrixXd xy;               ///< one row (x, y) per shape
  int m = 0;                        ///< the fingerprints' size
};

/// Embeds the shapes of `collection` whose label is not in `excluded_labels` (one dominant class
/// squeezes the rest of the map into a corner). Throws InputError(`where`) for an excluded
/// label no shape has (a misspelt one would otherwise exclude nothing) and when fewer than 3
/// shapes remain.
ShapeSpace embed_collection(const Collection& collection,
                            const std::vector<std::string>& excluded_labels,
                            const std::string& where);

}  // namespace shapeprint
