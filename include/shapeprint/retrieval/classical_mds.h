// Classical multidimensional scaling (Torgerson; Cox & Cox 1994, the paper's [CC94]): points
// whose Euclidean distances best match a distance matrix, used to draw the shape space
// (Figure 10) from the distances 1 - r between fingerprints.
#pragma once

#include <Eigen/Core>

namespace shapeprint {

/// `distances`: symmetric n x n, zero diagonal. Returns n x `dimensions` coordinates: the top
/// eigenvectors of the double-centred -D^2 / 2 scaled by the square roots of their eigenvalues
/// (negative eigenvalues, from non-Euclidean distances, give zero columns).
Eigen::MatrixXd classical_mds(const Eigen::MatrixXd& distances, int dimensions = 2);

}  // namespace shapeprint
