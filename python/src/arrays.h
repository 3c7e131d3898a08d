// numpy arrays to and from the library's vectors of fixed-size Eigen vectors (N x 3, copied).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Core>
#include <cstdint>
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

/// An N x 3 array of vertex indices (any integer dtype) as triangles; TypeError for another
/// dtype (floats are not truncated), ValueError naming the face for an index outside
/// [0, vertex_count) (before narrowing, so 2**32 + 2 does not become 2).
inline std::vector<Eigen::Vector3i> faces_of(const pybind11::handle& object,
                                             std::int64_t vertex_count) {
  const pybind11::array raw = pybind11::array::ensure(object);
  if (!raw) throw pybind11::type_error("faces must be an N x 3 array of integers");
  const char kind = raw.dtype().kind();
  if (raw.size() > 0 && kind != 'i' && kind != 'u')
    throw pybind11::type_error("faces must be integers, not " +
                               std::string(pybind11::str(raw.dtype())));
  const std::vector<Eigen::Matrix<std::int64_t, 3, 1>> wide = rows_of<std::int64_t>(raw, "faces");
  std::vector<Eigen::Vector3i> faces(wide.size());
  for (std::size_t f = 0; f < wide.size(); ++f) {
    const std::int64_t low = wide[f].minCoeff(), high = wide[f].maxCoeff();
    if (low < 0 || high >= vertex_count)
      throw std::invalid_argument("face " + std::to_string(f) +
                                  " refers to a vertex out of range (index " +
                                  std::to_string(low < 0 ? low : high) + ", " +
                                  std::to_string(vertex_count) + " vertices)");
    faces[f] = wide[f].cast<int>();
  }
  return faces;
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
