#pragma once
// The pieces of the extension module cipg._core, one binding function per area, and the
// environment wrapper the vector environment shares.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "core/params.h"
#include "core/rng.h"
#include "envs/environment.h"
#include "envs/registry.h"
#include "envs/scene.h"

namespace cipg {
class Renderer;
}

namespace cipg::python {

namespace py = pybind11;

/// Python keyword values (bool, int, float, str) as cipg's textual parameters; TypeError otherwise.
ParamMap param_map(const py::dict& params);

/// One environment from the registry with its observation and state buffers and, once render()
/// is called, an off-screen renderer.
class PyEnvironment {
 public:
  /// Builds (id, backend) with `params` over the defaults; `noise` false applies the entry's noise_off.
  PyEnvironment(const std::string& id, const std::string& backend, const py::dict& params, bool noise);
  ~PyEnvironment();

  /// Reseeds the RNG with `seed` if given (else continues its stream), draws a start state; the observation.
  py::array_t<double> reset(const py::object& seed);
  /// One step under an integer action: (observation, reward, terminated, truncated, applied_input).
  py::tuple step(const py::handle& action);
  /// Sets the full state (spec().state.dim() float values).
  void set_state(const py::handle& state);
  /// The full state.
  py::array_t<double> get_state() const;
  /// The observation of the current state.
  py::array_t<double> observe() const;
  /// A training-distribution state drawn with the caller's generator.
  py::array_t<double> sample_state(Rng& rng) const;
  /// The current state drawn as a height x width x 3 uint8 image.
  py::array_t<uint8_t> render(int width, int height);

  /// The static description.
  const EnvSpec& spec() const { return env_->spec(); }
  /// The wrapped environment.
  Environment& env() const { return *env_; }

 private:
  const EnvironmentEntry* entry_;
  std::unique_ptr<Environment> env_;
  mutable std::vector<double> obs_, state_;
  std::unique_ptr<Renderer> renderer_;
  Scene scene_;
};

/// Registry functions, cipg.Rng and the raw environment class.
void bind_environments(py::module_& m);
/// The batched vector environment.
void bind_vector_env(py::module_& m);
/// The critics (RLSTD, RC, RRC, FRRC, TD(0)).
void bind_critics(py::module_& m);
/// The feature maps.
void bind_features(py::module_& m);
/// The task table's Gymnasium registration data.
void bind_tasks(py::module_& m);
/// cipg.benchmark: a Python agent through a task's protocol (bind_benchmark.cc).
void bind_benchmark(py::module_& m);

}  // namespace cipg::python
