// cipg._core.RawVectorEnv: a thin binding of the batch engine's VectorEnvironment (envs/vector_env.h)
// with NumPy views of its buffers (no copy per step) and the GIL released while it steps.
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "envs/registry.h"
#include "envs/vector_env.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/object_guard.h"

namespace cipg::python {

namespace {

// The vector environment and the thread count it was built with.
struct RawVectorEnv {
  std::unique_ptr<VectorEnvironment> env;
  int threads = 1;
  ObjectGuard guard;  // held by every method that touches env: one call at a time (object_guard.h)
};

AutoresetMode parse_mode(const std::string& mode) {
  if (mode == "next_step") return AutoresetMode::kNextStep;
  if (mode == "same_step") return AutoresetMode::kSameStep;
  throw InputError("autoreset_mode '" + mode + "' is not known; expected one of next_step, same_step");
}

RawVectorEnv make_raw(const std::string& id, int num_envs, const std::string& backend, const py::dict& params,
                      bool noise, int num_threads, const std::string& mode, bool registered_batch) {
  require_input(num_envs >= 1 && num_envs <= 1 << 20,
                "num_envs = " + std::to_string(num_envs) + " is outside [1, 1048576]");
  require_input(num_threads >= 1 && num_threads <= 1024,
                "num_threads = " + std::to_string(num_threads) + " is outside [1, 1024]");
  const EnvironmentEntry& entry = find_environment(id, backend);
  ParamMap values = param_map(params);
  if (!noise)
    for (const auto& [k, v] : entry.noise_off) values[k] = v;
  VectorOptions options;
  options.threads = num_threads;
  options.autoreset = parse_mode(mode);
  options.registered_batch = registered_batch;
  RawVectorEnv raw;
  {
    py::gil_scoped_release release;  // building 10^5 physics worlds takes a while
    raw.env = make_vector_environment(id, backend, values, num_envs, options);
  }
  raw.threads = num_threads;
  return raw;
}

// A read-only NumPy view of a buffer owned by `owner` (kept alive by the view).
template <class T>
py::array view(const py::object& owner, const T* data, std::vector<py::ssize_t> shape, const py::dtype& dtype) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = static_cast<py::ssize_t>(sizeof(T));
  for (size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  py::array a(dtype, shape, strides, const_cast<T*>(data), owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

}  // namespace

void bind_vector_env(py::module_& m) {
  py::class_<RawVectorEnv>(m, "RawVectorEnv",
                           "N environments stepped in C++ by the batch engine with the GIL released (no Gymnasium layer).")
      .def(py::init(&make_raw), py::arg("id"), py::arg("num_envs"), py::arg("backend") = "analytic",
           py::arg("params") = py::dict(), py::arg("noise") = true, py::arg("num_threads") = 1,
           py::arg("autoreset_mode") = "next_step", py::arg("registered_batch") = true)
      .def_property_readonly("num_envs", [](const RawVectorEnv& r) { return r.env->size(); }, "Number of environments N.")
      .def_property_readonly("num_threads", [](const RawVectorEnv& r) { return r.threads; }, "Threads that step them.")
      .def_property_readonly("autoreset_mode",
                             [](const RawVectorEnv& r) {
                               return r.env->mode() == AutoresetMode::kNextStep ? "next_step" : "same_step";
                             },
                             "'next_step' or 'same_step'.")
      .def_property_readonly("kind", [](const RawVectorEnv& r) { return std::string(r.env->kind()); },
                             "How the lanes are computed: 'simd' (the problem's SIMD kernel, a few ulp from the scalar "
                             "model), 'engine' (an engine's shared worlds) or 'scalar' (one environment per lane).")
      .def(
          "reset",
          [](RawVectorEnv& r, const py::object& seeds, const py::object& mask) {
            const auto hold = r.guard.hold();
            const int n = r.env->size();
            std::vector<std::optional<uint64_t>> values;
            if (!seeds.is_none()) {
              for (const auto& s : seeds)
                values.push_back(s.is_none() ? std::nullopt
                                             : std::optional<uint64_t>(seed_value(s, "seed of environment " +
                                                                                         std::to_string(values.size()))));
              require_input(static_cast<int>(values.size()) == n,
                            "reset: got " + std::to_string(values.size()) + " seeds for " + std::to_string(n) +
                                " environments");
            }
            std::vector<uint8_t> flags;
            if (!mask.is_none()) {
              for (const auto& f : mask) flags.push_back(py::cast<bool>(f) ? 1 : 0);
              require_input(static_cast<int>(flags.size()) == n, "reset: got a mask of " +
                                                                     std::to_string(flags.size()) + " flags for " +
                                                                     std::to_string(n) + " environments");
            }
            py::gil_scoped_release release;
            r.env->reset(values, flags);
          },
          py::arg("seeds") = py::none(), py::arg("mask") = py::none(),
          "Resets the environments flagged by mask (None: every one); seeds is None (continue every stream) or "
          "one int-or-None per environment.")
      .def(
          "step",
          [](RawVectorEnv& r, const py::handle& actions) {
            const auto hold = r.guard.hold();
            // every action in range, Python ints beyond 64 bits included (python/src/arrays.h)
            const auto a = integer_array(actions, r.env->spec().id + ": actions", 0, r.env->spec().num_actions() - 1);
            const int n = r.env->size();
            if (a.ndim() != 1 || a.shape(0) != n)
              throw py::value_error("actions must have shape (" + std::to_string(n) + ",); got " +
                                    py::str(py::tuple(a.attr("shape"))).cast<std::string>());
            py::gil_scoped_release release;
            r.env->step({a.data(), static_cast<size_t>(n)});
          },
          py::arg("actions"), "Steps every environment (one integer action each) and applies the autoreset rule.")
      .def_property_readonly("id", [](const RawVectorEnv& r) { return r.env->spec().id; }, "The environment id.")
      .def(
          "views",
          [](py::object self) {
            const VectorEnvironment& v = *self.cast<RawVectorEnv&>().env;
            const py::ssize_t n = v.size(), d = v.obs_dim();
            const py::dtype f64 = py::dtype::of<double>(), flag = py::dtype("bool");
            py::dict out;
            out["observations"] = view(self, v.observations(), {n, d}, f64);
            out["rewards"] = view(self, v.rewards(), {n}, f64);
            out["terminated"] = view(self, v.terminated(), {n}, flag);
            out["truncated"] = view(self, v.truncated(), {n}, flag);
            out["final_observations"] = view(self, v.final_observations(), {n, d}, f64);
            out["ended"] = view(self, v.ended(), {n}, flag);
            return out;
          },
          "Read-only NumPy views of the output buffers, overwritten in place by every reset() and step().")
      .def(
          "get_state",
          [](RawVectorEnv& r, int i) {
            const auto hold = r.guard.hold();
            require_input(i >= 0 && i < r.env->size(), "environment index " + std::to_string(i) + " is outside [0, " +
                                                           std::to_string(r.env->size() - 1) + "]");
            std::vector<double> s(static_cast<size_t>(r.env->spec().state.dim()));
            r.env->get_state(i, s);
            return to_array(s);
          },
          py::arg("index"), "The full state of environment `index`.");
}

}  // namespace cipg::python
