// cipg._core.RawVectorEnv: the batched environments of vector_env.h with NumPy views of their
// buffers (no copy per step) and the GIL released while they step.
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "envs/registry.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/vector_env.h"

namespace cipg::python {

namespace {

AutoresetMode parse_mode(const std::string& mode) {
  if (mode == "next_step") return AutoresetMode::kNextStep;
  if (mode == "same_step") return AutoresetMode::kSameStep;
  throw InputError("autoreset_mode '" + mode + "' is not known; expected one of next_step, same_step");
}

std::unique_ptr<BatchedEnvironments> make_batch(const std::string& id, int num_envs, const std::string& backend,
                                                const py::dict& params, bool noise, int num_threads,
                                                const std::string& mode) {
  require_input(num_envs >= 1 && num_envs <= 1 << 20,
                "num_envs = " + std::to_string(num_envs) + " is outside [1, 1048576]");
  require_input(num_threads >= 1 && num_threads <= 1024,
                "num_threads = " + std::to_string(num_threads) + " is outside [1, 1024]");
  const EnvironmentEntry& entry = find_environment(id, backend);
  ParamMap values = param_map(params);
  if (!noise)
    for (const auto& [k, v] : entry.noise_off) values[k] = v;
  std::vector<std::unique_ptr<Environment>> envs;
  envs.reserve(static_cast<size_t>(num_envs));
  for (int i = 0; i < num_envs; ++i) envs.push_back(entry.make(values));
  return std::make_unique<BatchedEnvironments>(std::move(envs), num_threads, parse_mode(mode));
}

// A read-only NumPy view of a buffer owned by `owner` (kept alive by the view).
template <class T>
py::array view(const py::object& owner, T* data, std::vector<py::ssize_t> shape, const py::dtype& dtype) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = static_cast<py::ssize_t>(sizeof(T));
  for (size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  py::array a(dtype, shape, strides, data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

}  // namespace

void bind_vector_env(py::module_& m) {
  py::class_<BatchedEnvironments>(m, "RawVectorEnv",
                                  "N environments stepped in C++ with the GIL released (no Gymnasium layer).")
      .def(py::init(&make_batch), py::arg("id"), py::arg("num_envs"), py::arg("backend") = "analytic",
           py::arg("params") = py::dict(), py::arg("noise") = true, py::arg("num_threads") = 1,
           py::arg("autoreset_mode") = "next_step")
      .def_property_readonly("num_envs", &BatchedEnvironments::size, "Number of environments N.")
      .def_property_readonly("num_threads", &BatchedEnvironments::threads, "Threads that step them.")
      .def_property_readonly("autoreset_mode",
                             [](const BatchedEnvironments& b) {
                               return b.mode() == AutoresetMode::kNextStep ? "next_step" : "same_step";
                             },
                             "'next_step' or 'same_step'.")
      .def(
          "reset",
          [](BatchedEnvironments& b, const py::object& seeds) {
            const auto hold = b.guard.hold();  // one call at a time (python/src/object_guard.h)
            std::vector<std::optional<uint64_t>> values;
            if (!seeds.is_none()) {
              for (const auto& s : seeds)
                values.push_back(s.is_none() ? std::nullopt
                                             : std::optional<uint64_t>(seed_value(s, "seed of environment " +
                                                                                         std::to_string(values.size()))));
              require_input(static_cast<int>(values.size()) == b.size(),
                            "reset: got " + std::to_string(values.size()) + " seeds for " + std::to_string(b.size()) +
                                " environments");
            }
            py::gil_scoped_release release;
            b.reset(values);
          },
          py::arg("seeds") = py::none(),
          "Resets every environment; seeds is None (continue every stream) or one int-or-None per environment.")
      .def(
          "step",
          [](BatchedEnvironments& b, const py::handle& actions) {
            const auto hold = b.guard.hold();
            const int64_t n = b.env(0).spec().num_actions();
            // every action in range, Python ints beyond 64 bits included (python/src/arrays.h)
            const auto a = integer_array(actions, b.env(0).spec().id + ": actions", 0, n - 1);
            if (a.ndim() != 1 || a.shape(0) != b.size())
              throw py::value_error("actions must have shape (" + std::to_string(b.size()) + ",); got " +
                                    py::str(py::tuple(a.attr("shape"))).cast<std::string>());
            const int64_t* data = a.data();
            py::gil_scoped_release release;
            b.step({data, static_cast<size_t>(b.size())});
          },
          py::arg("actions"), "Steps every environment (one integer action each) and applies the autoreset rule.")
      .def_property_readonly("id", [](BatchedEnvironments& b) { return b.env(0).spec().id; }, "The environment id.")
      .def(
          "views",
          [](py::object self) {
            auto& b = self.cast<BatchedEnvironments&>();
            const py::ssize_t n = b.size(), d = b.obs_dim();
            const py::dtype f64 = py::dtype::of<double>(), flag = py::dtype("bool");
            py::dict v;
            v["observations"] = view(self, b.observations(), {n, d}, f64);
            v["rewards"] = view(self, b.rewards(), {n}, f64);
            v["terminated"] = view(self, b.terminated(), {n}, flag);
            v["truncated"] = view(self, b.truncated(), {n}, flag);
            v["final_observations"] = view(self, b.final_observations(), {n, d}, f64);
            v["ended"] = view(self, b.ended(), {n}, flag);
            return v;
          },
          "Read-only NumPy views of the output buffers, overwritten in place by every reset() and step().")
      .def(
          "get_state",
          [](BatchedEnvironments& b, int i) {
            const auto hold = b.guard.hold();
            require_input(i >= 0 && i < b.size(), "environment index " + std::to_string(i) + " is outside [0, " +
                                                      std::to_string(b.size() - 1) + "]");
            std::vector<double> s(static_cast<size_t>(b.env(i).spec().state.dim()));
            b.env(i).get_state(s);
            return to_array(s);
          },
          py::arg("index"), "The full state of environment `index`.");
}

}  // namespace cipg::python
