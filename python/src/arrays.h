#pragma once
// Checks and conversions between NumPy arrays and the spans and vectors of cipg's interfaces,
// shared by the binding files. A wrong dtype is a TypeError, a wrong shape or value a ValueError,
// so that nothing reaches C++ that could abort the interpreter.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace cipg::python {

namespace py = pybind11;

/// A float64 copy-free view of `obj` if it already is a C-contiguous float64 array, else a
/// converted copy (integers convert exactly); a bool, complex, text or object dtype is a TypeError
/// naming `what`.
py::array_t<double, py::array::c_style> real_array(const py::handle& obj, const std::string& what);

/// `obj` as a 1-D float64 array of `size` values (ValueError naming `what` otherwise).
py::array_t<double, py::array::c_style> real_vector(const py::handle& obj, py::ssize_t size, const std::string& what);

/// `obj` as a C-contiguous int64 array (integer dtypes only; TypeError naming `what` otherwise).
/// Every value must lie in [lo, hi]: a ValueError "WHAT[i] V is out of range; expected lo..hi"
/// otherwise, also for Python ints beyond 64 bits (which NumPy holds as objects, or wraps as uint64).
py::array_t<int64_t, py::array::c_style> integer_array(const py::handle& obj, const std::string& what,
                                                       int64_t lo = INT64_MIN, int64_t hi = INT64_MAX);

/// A Python int (or NumPy integer), not a bool, in [lo, hi]: TypeError naming `what` for another
/// type, ValueError "WHAT V is out of range; expected lo..hi" for any int outside, 2^63 and beyond
/// included (pybind11's cast said only "Unable to cast").
int64_t integer_scalar(const py::handle& obj, const std::string& what, int64_t lo = INT64_MIN, int64_t hi = INT64_MAX);

/// A non-negative Python integer below 2^64 as a seed; TypeError or ValueError naming `what`.
uint64_t seed_value(const py::handle& obj, const std::string& what);

/// A new 1-D float64 array holding `values`.
py::array_t<double> to_array(std::span<const double> values);

/// The span of a C-contiguous float64 array.
inline std::span<const double> span_of(const py::array_t<double, py::array::c_style>& a) {
  return {a.data(), static_cast<size_t>(a.size())};
}

}  // namespace cipg::python
