// cipg._core: the extension module behind the Python package cipg (python/cipg/).
#include <pybind11/pybind11.h>

#include "core/error.h"
#include "core/version.h"
#include "envs/box2d/registry.h"
#include "envs/bullet/registry.h"
#include "python/src/bindings.h"

PYBIND11_MODULE(_core, m) {
  m.doc() = "cipg's environments, vector environment, critics and feature maps (C++ core of the cipg package).";
  m.attr("__version__") = cipg::version();
  cipg::register_bullet_environments();
  cipg::register_box2d_environments();

  // InputError (bad user input, core/error.h) is a ValueError carrying cipg's message; a broken
  // internal invariant (std::logic_error) stays a RuntimeError, pybind11's default.
  pybind11::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const cipg::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  cipg::python::bind_environments(m);
  cipg::python::bind_vector_env(m);
  cipg::python::bind_critics(m);
  cipg::python::bind_features(m);
  cipg::python::bind_tasks(m);
  cipg::python::bind_benchmark(m);
}
