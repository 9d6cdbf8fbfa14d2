// Python arguments → the core's fixed-size types, checked: a wrong shape, a value that is not a
// number, or (where the caller asks) NaN/Inf is a ValueError naming the argument, never a crash
// and never a silent resize. Shared by the three binding files.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "wam/core/types.h"

namespace wam::python {

namespace py = pybind11;

enum class Finite { kRequired, kAllowed };

inline std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i > 0 ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");  // numpy's spelling: (3,), (6, 4), ()
}

// A C-contiguous double array from any sequence of numbers (list, tuple, numpy array).
inline py::array_t<double, py::array::c_style | py::array::forcecast> numbers(const py::handle& obj, const char* name) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!a)
    throw py::value_error(std::string(name) + ": expected numbers, got " +
                          std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  return a;
}

inline void check_finite(const double* v, py::ssize_t n, const char* name) {
  for (py::ssize_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) throw py::value_error(std::string(name) + ": not finite (NaN or Inf) at index " + std::to_string(i));
}

// A vector of exactly R numbers, shape (R,).
template <int R>
Vec<double, R> vec_arg(const py::handle& obj, const char* name, Finite finite = Finite::kRequired) {
  const auto a = numbers(obj, name);
  if (a.ndim() != 1 || a.shape(0) != R)
    throw py::value_error(std::string(name) + ": expected " + std::to_string(R) + " values, shape (" + std::to_string(R) +
                          ",), got shape " + shape_text(a));
  if (finite == Finite::kRequired) check_finite(a.data(), R, name);
  Vec<double, R> v;
  for (int i = 0; i < R; ++i) v(i) = a.data()[i];
  return v;
}

// A matrix of exactly R×C numbers, shape (R, C).
template <int R, int C>
Mat<double, R, C> mat_arg(const py::handle& obj, const char* name, Finite finite = Finite::kRequired) {
  const auto a = numbers(obj, name);
  if (a.ndim() != 2 || a.shape(0) != R || a.shape(1) != C)
    throw py::value_error(std::string(name) + ": expected shape (" + std::to_string(R) + ", " + std::to_string(C) +
                          "), got shape " + shape_text(a));
  if (finite == Finite::kRequired) check_finite(a.data(), R * C, name);
  Mat<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) m(r, c) = a.data()[r * C + c];  // C-contiguous: row-major
  return m;
}

// An integer within [lo, hi] (the C++ parameter's range): a Python int or anything integral
// (a numpy integer; operator.index), not a bool or a float; ValueError naming it otherwise.
inline std::int64_t int_arg(const py::handle& obj, const char* name, std::int64_t lo, std::int64_t hi) {
  PyObject* index = py::isinstance<py::bool_>(obj) ? nullptr : PyNumber_Index(obj.ptr());
  if (!index) {
    PyErr_Clear();
    throw py::value_error(std::string(name) + ": expected an integer, got " +
                          std::string(py::str(py::type::handle_of(obj).attr("__name__"))));
  }
  const py::int_ i = py::reinterpret_steal<py::int_>(index);
  // Compared as Python integers, so that a value beyond 64 bits is refused, not wrapped.
  if (i < py::int_(lo) || i > py::int_(hi))
    throw py::value_error(std::string(name) + ": " + std::string(py::repr(i)) + " is outside [" + std::to_string(lo) +
                          ", " + std::to_string(hi) + "]");
  return i.cast<std::int64_t>();
}

}  // namespace wam::python
