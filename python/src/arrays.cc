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

py::array_t<int64_t, py::array::c_style> integer_array(const py::handle& obj, const std::string& what) {
  if (py::isinstance<py::array_t<int64_t, py::array::c_style>>(obj))
    return py::reinterpret_borrow<py::array_t<int64_t, py::array::c_style>>(obj);
  py::array a = py::module_::import("numpy").attr("asarray")(obj);
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u')
    throw py::type_error(what + " must hold integers (an integer dtype); got " + dtype_text(a));
  return py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
}

int64_t integer_scalar(const py::handle& obj, const std::string& what) {
  const bool is_int = (PyLong_Check(obj.ptr()) && !PyBool_Check(obj.ptr())) ||
                      py::isinstance(obj, py::module_::import("numpy").attr("integer"));
  if (!is_int) throw py::type_error(what + " must be an integer; got " + dtype_text(obj));
  return obj.cast<int64_t>();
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
