// cipg._core.FeatureMap: the feature maps of algorithms/features.h (Gaussian RBF grids, and each
// task's default layout) applied to one observation or a batch of them.
#include <pybind11/eigen.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "algorithms/features.h"
#include "core/error.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "tasks/task.h"

namespace cipg::python {

namespace {

/// A feature map and the observation dimension it reads.
class PyFeatureMap {
 public:
  PyFeatureMap(std::unique_ptr<FeatureMap> map, int obs_dim, const RbfFeatures* rbf)
      : map_(std::move(map)), obs_dim_(obs_dim), rbf_(rbf) {}

  // phi of one observation (d,) -> (n,), or of a batch (k, d) -> (k, n)
  py::array_t<double> call(const py::handle& obs) const {
    const auto o = real_array(obs, "observation");
    const int n = map_->dim();
    const auto d = static_cast<py::ssize_t>(obs_dim_);
    if (o.ndim() == 1 && o.shape(0) == d) {
      py::array_t<double> phi(n);
      map_->compute({o.data(), static_cast<size_t>(d)}, Eigen::Map<Eigen::VectorXd>(phi.mutable_data(), n));
      return phi;
    }
    if (o.ndim() == 2 && o.shape(1) == d) {
      const py::ssize_t k = o.shape(0);
      py::array_t<double> phi({k, static_cast<py::ssize_t>(n)});
      double* out = phi.mutable_data();
      for (py::ssize_t i = 0; i < k; ++i)
        map_->compute({o.data() + i * d, static_cast<size_t>(d)}, Eigen::Map<Eigen::VectorXd>(out + i * n, n));
      return phi;
    }
    throw py::value_error("observation must have shape (" + std::to_string(d) + ",) or (k, " + std::to_string(d) +
                          "); got " + py::str(py::tuple(o.attr("shape"))).cast<std::string>());
  }

  int dim() const { return map_->dim(); }
  int obs_dim() const { return obs_dim_; }
  const RbfFeatures* rbf() const { return rbf_; }

 private:
  std::unique_ptr<FeatureMap> map_;
  int obs_dim_;
  const RbfFeatures* rbf_;  // map_ as an RBF grid, or null
};

PyFeatureMap make_rbf(const std::vector<std::vector<double>>& axis_centers, const py::handle& scale, double sigma,
                      bool constant, std::vector<int> components) {
  const auto axes = static_cast<int>(axis_centers.size());
  require_input(axes >= 1 && axes <= RbfFeatures::kMaxAxes,
                "rbf: " + std::to_string(axes) + " axes; expected 1 to " + std::to_string(RbfFeatures::kMaxAxes));
  const auto s = real_vector(scale, axes, "rbf scale");
  for (int i = 0; i < axes; ++i) {
    const double v = s.data()[i];
    require_input(std::isfinite(v) && v > 0, "rbf: scale[" + std::to_string(i) + "] = " + format_double(v) +
                                                 "; expected a finite number > 0");
    const auto& c = axis_centers[static_cast<size_t>(i)];
    require_input(!c.empty() && c.size() <= RbfFeatures::kMaxCentersPerAxis,
                  "rbf: axis " + std::to_string(i) + " has " + std::to_string(c.size()) + " centres; expected 1 to " +
                      std::to_string(RbfFeatures::kMaxCentersPerAxis));
    for (double x : c) require_input(std::isfinite(x), "rbf: axis " + std::to_string(i) + " has a non-finite centre");
  }
  require_input(std::isfinite(sigma) && sigma > 0, "rbf: sigma = " + format_double(sigma) + "; expected a finite number > 0");
  if (components.empty())
    for (int i = 0; i < axes; ++i) components.push_back(i);
  require_input(static_cast<int>(components.size()) == axes,
                "rbf: " + std::to_string(components.size()) + " components for " + std::to_string(axes) + " axes");
  for (int c : components) require_input(c >= 0 && c < 64, "rbf: component " + std::to_string(c) + " is outside [0, 63]");
  const int obs_dim = *std::max_element(components.begin(), components.end()) + 1;
  auto map = std::make_unique<RbfFeatures>(axis_centers, Eigen::Map<const Eigen::VectorXd>(s.data(), axes), sigma,
                                           constant, components);
  const RbfFeatures* rbf = map.get();
  return PyFeatureMap(std::move(map), obs_dim, rbf);
}

}  // namespace

void bind_features(py::module_& m) {
  py::class_<PyFeatureMap>(m, "FeatureMap", "A map phi from observations to feature vectors (algorithms/features.h).")
      .def("__call__", &PyFeatureMap::call, py::arg("observation"),
           "phi of one observation (d,) -> (n,), or row by row of a batch (k, d) -> (k, n).")
      .def_property_readonly("dim", &PyFeatureMap::dim, "Number of features n.")
      .def_property_readonly("obs_dim", &PyFeatureMap::obs_dim, "Observation components the map reads.")
      .def_property_readonly(
          "centers",
          [](const PyFeatureMap& f) -> py::object {
            if (!f.rbf()) return py::none();
            return py::cast(f.rbf()->centers());
          },
          "RBF centres (K x axes) in scaled coordinates, in feature order.")
      .def_property_readonly(
          "sigma", [](const PyFeatureMap& f) -> py::object { return f.rbf() ? py::cast(f.rbf()->sigma()) : py::none(); },
          "RBF width in scaled coordinates.");

  m.def("rbf_features", &make_rbf, py::arg("axis_centers"), py::arg("scale"), py::arg("sigma"),
        py::arg("constant") = true, py::arg("components") = std::vector<int>{},
        "Gaussian RBFs on the tensor grid of per-axis centres over z_i = obs[components[i]] / scale[i].");
  m.def(
      "task_features",
      [](const PyEnvironment& env) {
        auto map = make_task_features(env.spec());
        const RbfFeatures* rbf = dynamic_cast<const RbfFeatures*>(map.get());
        return PyFeatureMap(std::move(map), env.spec().observation.dim(), rbf);
      },
      py::arg("env"), "The default feature map of the environment's task (tasks/, docs/tasks.md).");
}

}  // namespace cipg::python
