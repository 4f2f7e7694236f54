// The environment registry and one environment, as seen from Python: the raw layer under the
// Gymnasium-style class of cipg/envs.py (which adds spaces, seeding rules and info dicts).
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "core/params.h"
#include "envs/registry.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "render/renderer.h"

namespace cipg::python {

namespace {

py::dict space_dict(const SpaceSpec& box) {
  py::dict d;
  d["names"] = box.names;
  d["units"] = box.units;
  d["low"] = to_array(box.low);
  d["high"] = to_array(box.high);
  return d;
}

const char* goal_name(EnvSpec::Goal goal) {
  switch (goal) {
    case EnvSpec::Goal::kSurvive: return "survive";
    case EnvSpec::Goal::kReach: return "reach";
    case EnvSpec::Goal::kNone: break;
  }
  return "none";
}

py::dict spec_dict(const EnvSpec& s) {
  py::dict d;
  d["id"] = s.id;
  d["backend"] = s.backend;
  d["state"] = space_dict(s.state);
  d["observation"] = space_dict(s.observation);
  d["action_names"] = s.action_names;
  d["input_name"] = s.input_name;
  d["input_unit"] = s.input_unit;
  d["max_episode_steps"] = s.max_episode_steps;
  d["goal"] = goal_name(s.goal);
  return d;
}

py::list param_list(const EnvironmentEntry& e) {
  py::list out;
  for (const ParamSpec& p : e.params()) {
    py::dict d;
    d["name"] = p.name;
    d["default"] = p.default_text;
    d["unit"] = p.unit;
    d["valid"] = p.valid_values();
    d["doc"] = p.doc;
    out.append(d);
  }
  return out;
}

// The RNG is trivially copyable, so its bytes are its whole state (same build and platform).
static_assert(std::is_trivially_copyable_v<Rng>);

py::bytes rng_state(PyEnvironment& e) {
  char bytes[sizeof(Rng)];
  std::memcpy(bytes, &e.env().rng(), sizeof bytes);
  return {bytes, sizeof bytes};
}

void set_rng_state(PyEnvironment& e, const py::bytes& state) {
  const std::string bytes = state;
  require_input(bytes.size() == sizeof(Rng), e.spec().id + ": an RNG state has " + std::to_string(sizeof(Rng)) +
                                                 " bytes; got " + std::to_string(bytes.size()));
  std::memcpy(&e.env().rng(), bytes.data(), sizeof(Rng));
}

}  // namespace

ParamMap param_map(const py::dict& params) {
  ParamMap values;
  for (const auto& [key, value] : params) {
    const std::string name = py::str(key).cast<std::string>();
    if (PyBool_Check(value.ptr())) {
      values[name] = value.cast<bool>() ? "true" : "false";
    } else if (PyFloat_Check(value.ptr())) {
      values[name] = format_double(value.cast<double>());  // shortest text that reads back exactly
    } else if (PyLong_Check(value.ptr()) || PyUnicode_Check(value.ptr())) {
      values[name] = py::str(value).cast<std::string>();
    } else {
      throw py::type_error("parameter '" + name + "' must be a bool, int, float or str; got " +
                           py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>());
    }
  }
  return values;
}

PyEnvironment::PyEnvironment(const std::string& id, const std::string& backend, const py::dict& params, bool noise)
    : entry_(&find_environment(id, backend)) {
  ParamMap values = param_map(params);
  if (!noise)
    for (const auto& [k, v] : entry_->noise_off) values[k] = v;
  env_ = entry_->make(values);
  const EnvSpec& s = env_->spec();
  obs_.resize(static_cast<size_t>(s.observation.dim()));
  state_.resize(static_cast<size_t>(s.state.dim()));
}

PyEnvironment::~PyEnvironment() = default;

py::array_t<double> PyEnvironment::reset(const py::object& seed) {
  if (!seed.is_none())
    env_->reset(seed_value(seed, spec().id + ": seed"), obs_);
  else
    env_->reset(obs_);
  return to_array(obs_);
}

py::tuple PyEnvironment::step(const py::handle& action) {
  const int n = spec().num_actions();
  const int64_t a = integer_scalar(action, spec().id + ": action", 0, n - 1);  // any int: a ValueError outside
  const StepResult r = env_->step(static_cast<int>(a), obs_);
  return py::make_tuple(to_array(obs_), r.reward, r.terminated, r.truncated, r.applied_input);
}

void PyEnvironment::set_state(const py::handle& state) {
  const auto s = real_vector(state, spec().state.dim(), spec().id + ": state");
  env_->set_state(span_of(s));
}

py::array_t<double> PyEnvironment::get_state() const {
  env_->get_state(state_);
  return to_array(state_);
}

py::array_t<double> PyEnvironment::observe() const {
  env_->observe(obs_);
  return to_array(obs_);
}

py::array_t<double> PyEnvironment::sample_state(Rng& rng) const {
  env_->sample_state(rng, state_);
  return to_array(state_);
}

py::array_t<uint8_t> PyEnvironment::render(int width, int height) {
  if (!renderer_ || renderer_->width() != width || renderer_->height() != height)
    renderer_ = std::make_unique<Renderer>(width, height);
  scene_ = Scene{};
  env_->describe(scene_);
  py::array_t<uint8_t> image({height, width, 3});
  renderer_->draw(scene_, Overlay{}, std::span<uint8_t>(image.mutable_data(), static_cast<size_t>(image.size())));
  return image;
}

void bind_environments(py::module_& m) {
  py::class_<Rng>(m, "Rng", "cipg's seeded PCG64 generator (core/rng.h), for sample_state.")
      .def(py::init([](const py::handle& seed) { return Rng(seed_value(seed, "Rng seed")); }), py::arg("seed"))
      .def("uniform", [](Rng& r) { return r.uniform(); }, "Next uniform double in [0, 1).");

  m.def("environment_ids", &environment_ids, "Registered environment ids.");
  m.def("environment_backends", [](const std::string& id) { return environment_backends(id); }, py::arg("id"),
        "Registered backends of environment `id`.");
  m.def("environment_params",
        [](const std::string& id, const std::string& backend) { return param_list(find_environment(id, backend)); },
        py::arg("id"), py::arg("backend") = "analytic",
        "Parameters of (id, backend): name, default, unit, valid values, meaning.");
  m.def(
      "environment_resolve",
      [](const std::string& id, const std::string& backend, const py::dict& params) {
        return find_environment(id, backend).resolve(param_map(params));
      },
      py::arg("id"), py::arg("backend") = "analytic", py::arg("params") = py::dict(),
      "Every parameter of (id, backend) as (name, value text) after applying `params` over the defaults, "
      "validated as the environment would (ValueError or TypeError naming the parameter).");
  m.def("environment_summary",
        [](const std::string& id, const std::string& backend) { return find_environment(id, backend).summary; },
        py::arg("id"), py::arg("backend") = "analytic", "One line describing (id, backend).");

  py::class_<PyEnvironment>(m, "RawEnvironment",
                            "One cipg environment (envs/environment.h) without the Gymnasium layer.")
      .def(py::init<const std::string&, const std::string&, const py::dict&, bool>(), py::arg("id"),
           py::arg("backend") = "analytic", py::arg("params") = py::dict(), py::arg("noise") = true)
      .def_property_readonly("spec", [](const PyEnvironment& e) { return spec_dict(e.spec()); },
                             "The environment's static description as a dict.")
      .def("reset", &PyEnvironment::reset, py::arg("seed") = py::none(),
           "Reseeds (if `seed` is given) or continues the RNG stream, draws a start state, returns the observation.")
      .def("step", &PyEnvironment::step, py::arg("action"),
           "Applies an action; returns (observation, reward, terminated, truncated, applied_input).")
      .def("set_state", &PyEnvironment::set_state, py::arg("state"), "Places the system in a full state.")
      .def("get_state", &PyEnvironment::get_state, "The full state.")
      .def("observe", &PyEnvironment::observe, "The observation of the current state.")
      .def("sample_state", &PyEnvironment::sample_state, py::arg("rng"),
           "A state from the training distribution drawn with `rng` (a cipg.Rng).")
      .def_property_readonly("elapsed_steps", [](const PyEnvironment& e) { return e.env().elapsed_steps(); },
                             "Steps since the last reset or set_state.")
      .def("rng_state", &rng_state, "The environment RNG's whole state as bytes (to save and continue its stream).")
      .def("set_rng_state", &set_rng_state, py::arg("state"),
           "Continues the RNG stream from a state returned by rng_state().")
      .def("render", &PyEnvironment::render, py::arg("width") = 600, py::arg("height") = 400,
           "The current state drawn off-screen (OSMesa) as a height x width x 3 uint8 array.");
}

}  // namespace cipg::python
