// The Python module magadcs._core (pybind11): what the parts of the binding share.
//
// Arrays cross the boundary as numpy arrays of doubles in C order; an array of points is (N, 3)
// and maps onto N Eigen::Vector3d without a copy (three doubles, no padding). Shapes are checked
// here and refused with magadcs::Error (Python: magadcs.Error), like every other bad input.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <span>
#include <string>

#include "magadcs/error.hpp"

namespace magadcs::python {

namespace py = pybind11;

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double), "Vector3d must be three packed doubles");

inline std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// An (N, 3) array as N points.
inline std::span<const Eigen::Vector3d> points(const Array& a, const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw Error(std::string(name) + ": expected an array of shape (N, 3), got shape " + shape_text(a));
  return {reinterpret_cast<const Eigen::Vector3d*>(a.data()), static_cast<std::size_t>(a.shape(0))};
}

// A 1-D array of n values (n < 0: any length).
inline std::span<const double> values(const Array& a, const char* name, py::ssize_t n = -1) {
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw Error(std::string(name) + ": expected a 1-D array" + (n >= 0 ? " of " + std::to_string(n) + " values" : "") +
                ", got shape " + shape_text(a));
  return {a.data(), static_cast<std::size_t>(a.shape(0))};
}

// A new (n, 3) array and its rows as points to write.
inline Array new_points(std::size_t n) { return Array({static_cast<py::ssize_t>(n), py::ssize_t{3}}); }
inline std::span<Eigen::Vector3d> rows(Array& a) {
  return {reinterpret_cast<Eigen::Vector3d*>(a.mutable_data()), static_cast<std::size_t>(a.shape(0))};
}

// An Eigen vector or matrix as a new numpy array (a vector 1-D, a matrix 2-D, row-major).
template <class M>
Array to_array(const Eigen::MatrixBase<M>& m) {
  if (m.cols() == 1) {
    Array a(static_cast<py::ssize_t>(m.rows()));
    for (Eigen::Index i = 0; i < m.rows(); ++i) a.mutable_data()[i] = m(i, 0);
    return a;
  }
  Array a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) a.mutable_data()[i * m.cols() + j] = m(i, j);
  return a;
}

// A numpy array of fixed shape as an Eigen matrix.
template <int R, int C>
Eigen::Matrix<double, R, C> to_matrix(const Array& a, const char* name) {
  const bool vec = C == 1;
  if ((vec && (a.ndim() != 1 || a.shape(0) != R)) || (!vec && (a.ndim() != 2 || a.shape(0) != R || a.shape(1) != C)))
    throw Error(std::string(name) + ": expected shape " +
                (vec ? "(" + std::to_string(R) + ",)" : "(" + std::to_string(R) + ", " + std::to_string(C) + ")") +
                ", got shape " + shape_text(a));
  Eigen::Matrix<double, R, C> m;
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < C; ++j) m(i, j) = a.data()[i * C + j];
  return m;
}

void bind_field(py::module_& m);
void bind_orbit(py::module_& m);
void bind_attitude(py::module_& m);
void bind_scenario(py::module_& m);

}  // namespace magadcs::python
