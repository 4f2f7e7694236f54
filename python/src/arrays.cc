#include "python/src/arrays.h"

namespace cipg::python {

namespace {

std::string dtype_text(const py::handle& obj) {
  if (py::isinstance<py::array>(obj)) return py::str(obj.attr("dtype")).cast<std::string>();
  return py::str(py::type::handle_of(obj).attr("__name__")).cast<std::string>();
}

}  // namespace

py::array_t<double, py::array::c_style> real_array(const py::handle& obj, const std::string& what) {
  if (py::isinstance<py::array_t<double, py::array::c_style>>(obj))
    return py::reinterpret_borrow<py::array_t<double, py::array::c_style>>(obj);
  // np.asarray first, so lists and scalars are judged by the dtype NumPy gives them
  py::array a = py::module_::import("numpy").attr("asarray")(obj);
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')  // integers convert exactly (safe casting); bool, complex, text do not
    throw py::type_error(what + " must hold real numbers (a float or integer dtype); got " + dtype_text(a));
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

py::array_t<double, py::array::c_style> real_vector(const py::handle& obj, py::ssize_t size, const std::string& what) {
  auto a = real_array(obj, what);
  if (a.ndim() != 1 || a.shape(0) != size)
    throw py::value_error(what + " must have shape (" + std::to_string(size) + ",); got " +
                          py::str(py::tuple(a.attr("shape"))).cast<std::string>());
  return a;
}

namespace {

bool is_python_integer(const py::handle& obj) {
  return (PyLong_Check(obj.ptr()) && !PyBool_Check(obj.ptr())) ||
         py::isinstance(obj, py::module_::import("numpy").attr("integer"));
}

// `value` (any Python int) in [lo, hi], compared as Python ints: no cast can overflow.
bool in_range(const py::object& value, int64_t lo, int64_t hi) {
  return !value.attr("__lt__")(py::int_(lo)).cast<bool>() && !value.attr("__gt__")(py::int_(hi)).cast<bool>();
}

[[noreturn]] void out_of_range(const std::string& what, const py::object& value, int64_t lo, int64_t hi) {
  throw py::value_error(what + " " + py::str(value).cast<std::string>() + " is out of range; expected " +
                        std::to_string(lo) + ".." + std::to_string(hi));
}

// Throws out_of_range for the first of data[0, size) outside [lo, hi]; one branch-free pass
// first (a per-element test with the array's accessors in the loop cost about 2 ns an element).
void require_in_range(const int64_t* data, py::ssize_t size, const std::string& what, int64_t lo, int64_t hi) {
  unsigned outside = 0;
  for (py::ssize_t i = 0; i < size; ++i)
    outside |= static_cast<unsigned>(data[i] < lo) | static_cast<unsigned>(data[i] > hi);
  if (!outside) return;
  for (py::ssize_t i = 0; i < size; ++i)
    if (data[i] < lo || data[i] > hi) out_of_range(what + "[" + std::to_string(i) + "]", py::int_(data[i]), lo, hi);
}

}  // namespace

py::array_t<int64_t, py::array::c_style> integer_array(const py::handle& obj, const std::string& what, int64_t lo,
                                                       int64_t hi) {
  if (!py::isinstance<py::array_t<int64_t, py::array::c_style>>(obj)) {
    const py::module_ np = py::module_::import("numpy");
    py::array a = np.attr("asarray")(obj);
    char kind = a.dtype().kind();
    if (kind == 'f' && !py::isinstance<py::array>(obj)) {
      // NumPy 1.x makes float64 of a list mixing small ints and 2^63 .. 2^64 - 1: read the list's
      // own Python ints instead (their range is checked below), never a rounded float
      py::array items = np.attr("asarray")(obj, "object");
      bool all_integers = true;
      for (const py::handle item : items.attr("ravel")().attr("tolist")()) all_integers = all_integers && is_python_integer(item);
      if (all_integers) {
        a = items;
        kind = 'O';
      }
    }
    if (kind == 'O' || kind == 'u') {  // ints beyond int64 (objects), or uint64 values that would wrap
      const py::list items = a.attr("ravel")().attr("tolist")();
      for (size_t i = 0; i < items.size(); ++i) {
        if (!is_python_integer(items[i])) throw py::type_error(what + " must hold integers (an integer dtype); got " + dtype_text(a));
        const py::object value = py::module_::import("builtins").attr("int")(items[i]);
        if (!in_range(value, lo, hi)) out_of_range(what + "[" + std::to_string(i) + "]", value, lo, hi);
      }
      if (kind == 'O') a = py::module_::import("numpy").attr("asarray")(items, "int64").attr("reshape")(a.attr("shape"));
    } else if (kind != 'i') {
      throw py::type_error(what + " must hold integers (an integer dtype); got " + dtype_text(a));
    }
    auto converted = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
    require_in_range(converted.data(), converted.size(), what, lo, hi);
    return converted;
  }
  auto a = py::reinterpret_borrow<py::array_t<int64_t, py::array::c_style>>(obj);
  require_in_range(a.data(), a.size(), what, lo, hi);
  return a;
}

int64_t integer_scalar(const py::handle& obj, const std::string& what, int64_t lo, int64_t hi) {
  if (!is_python_integer(obj)) throw py::type_error(what + " must be an integer; got " + dtype_text(obj));
  const py::object value = py::module_::import("builtins").attr("int")(obj);
  if (!in_range(value, lo, hi)) out_of_range(what, value, lo, hi);
  return value.cast<int64_t>();
}

uint64_t seed_value(const py::handle& obj, const std::string& what) {
  const bool is_int = (PyLong_Check(obj.ptr()) && !PyBool_Check(obj.ptr())) ||
                      py::isinstance(obj, py::module_::import("numpy").attr("integer"));
  if (!is_int) throw py::type_error(what + " must be an integer in [0, 2^64 - 1]; got " + dtype_text(obj));
  const py::object value = py::module_::import("builtins").attr("int")(obj);
  if (value.attr("__lt__")(0).cast<bool>() || value.attr("__gt__")(py::int_(UINT64_MAX)).cast<bool>())
    throw py::value_error(what + " = " + py::str(value).cast<std::string>() + " is outside [0, 2^64 - 1]");
  return value.cast<uint64_t>();
}

py::array_t<double> to_array(std::span<const double> values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

}  // namespace cipg::python
