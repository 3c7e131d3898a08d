// numpy arrays to and from the library's vectors of fixed-size Eigen vectors (N x 3, copied).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace shapeprint::python {

/// An N x 3 array of `Scalar` as N vectors; std::invalid_argument (ValueError) naming `what` for
/// another shape.
template <typename Scalar>
std::vector<Eigen::Matrix<Scalar, 3, 1>> rows_of(const pybind11::handle& object, const char* what) {
  const auto array =
      pybind11::array_t<Scalar, pybind11::array::c_style | pybind11::array::forcecast>::ensure(
          object);
  if (!array || array.ndim() != 2 || array.shape(1) != 3)
    throw std::invalid_argument(std::string(what) + " must be an N x 3 array");
  std::vector<Eigen::Matrix<Scalar, 3, 1>> rows(array.shape(0));
  const Scalar* data = array.data();
  for (std::size_t i = 0; i < rows.size(); ++i)
    rows[i] = Eigen::Matrix<Scalar, 3, 1>(data[3 * i], data[3 * i + 1], data[3 * i + 2]);
  return rows;
}

/// N vectors as an N x 3 array of `Scalar`.
template <typename Scalar, typename Vector>
pybind11::array_t<Scalar> array_of(const std::vector<Vector>& rows) {
  pybind11::array_t<Scalar> out(
      {static_cast<pybind11::ssize_t>(rows.size()), pybind11::ssize_t{3}});
  Scalar* data = out.mutable_data();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int k = 0; k < 3; ++k) data[3 * i + k] = static_cast<Scalar>(rows[i][k]);
  return out;
}

/// A 4 x 4 matrix as a numpy array.
inline pybind11::array_t<double> matrix_of(const Eigen::Matrix4d& m) {
  pybind11::array_t<double> out({4, 4});
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.mutable_at(r, c) = m(r, c);
  return out;
}

}  // namespace shapeprint::python
