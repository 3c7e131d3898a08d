#include "shapeprint/retrieval/classical_mds.h"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace shapeprint {

Eigen::MatrixXd classical_mds(const Eigen::MatrixXd& d, int dimensions) {
  const Eigen::Index n = d.rows();
  if (d.cols() != n) throw std::invalid_argument("MDS needs a square distance matrix");
  if (n == 0) return Eigen::MatrixXd(0, dimensions);
  const Eigen::MatrixXd centring =
      Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / n);
  const Eigen::MatrixXd b = -0.5 * centring * d.cwiseProduct(d) * centring;
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(b);  // ascending eigenvalues
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, dimensions);
  for (int k = 0; k < dimensions && k < n; ++k) {
    const double lambda = eigen.eigenvalues()(n - 1 - k);
    if (lambda > 0) out.col(k) = eigen.eigenvectors().col(n - 1 - k) * std::sqrt(lambda);
  }
  return out;
}

}  // namespace shapeprint
