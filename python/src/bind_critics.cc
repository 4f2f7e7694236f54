// cipg._core.Critic: the five linear critics of algorithms/critic.h on NumPy feature vectors.
#include <pybind11/eigen.h>

#include <memory>
#include <string>

#include "algorithms/critic.h"
#include "core/error.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/object_guard.h"

namespace cipg::python {

namespace {

/// A critic with its discount gamma: update(phi, r, phi', discount) bootstraps with gamma * discount.
/// update_batch releases the GIL, so every method that touches the critic holds its guard
/// (python/src/object_guard.h): one critic used from two threads is updated one call at a time.
class PyCritic {
 public:
  PyCritic(const std::string& kind, int n, double gamma, const CriticParams& params) : gamma_(gamma) {
    require_input(n >= 1 && n <= 4096, "critic: n = " + std::to_string(n) + " is outside [1, 4096]");
    require_input(gamma >= 0 && gamma <= 1, "critic: gamma = " + format_double(gamma) + " is outside [0, 1]");
    critic_ = make_critic(parse_critic_kind(kind), n, params);
  }

  bool update(const py::handle& phi, double reward, const py::handle& phi_next, double discount) {
    const auto hold = guard_.hold();
    const int n = critic_->feature_dim();
    const auto p = real_vector(phi, n, "phi");
    const auto q = real_vector(phi_next, n, "phi_next");
    require_input(discount >= 0 && discount <= 1,
                  "critic update: discount = " + format_double(discount) + " is outside [0, 1]");
    return critic_->update(Eigen::Map<const Eigen::VectorXd>(p.data(), n), reward, gamma_ * discount,
                           Eigen::Map<const Eigen::VectorXd>(q.data(), n));
  }

  int update_batch(const py::handle& phi, const py::handle& rewards, const py::handle& phi_next,
                   const py::handle& discounts) {
    const auto hold = guard_.hold();
    const int n = critic_->feature_dim();
    const auto p = real_array(phi, "phi"), q = real_array(phi_next, "phi_next");
    const auto r = real_array(rewards, "rewards"), g = real_array(discounts, "discounts");
    const py::ssize_t k = p.ndim() == 2 ? p.shape(0) : -1;
    if (p.ndim() != 2 || p.shape(1) != n || q.ndim() != 2 || q.shape(0) != k || q.shape(1) != n)
      throw py::value_error("update_batch: phi and phi_next must have shape (k, " + std::to_string(n) + ")");
    if (r.ndim() != 1 || r.shape(0) != k || g.ndim() != 1 || g.shape(0) != k)
      throw py::value_error("update_batch: rewards and discounts must have shape (k,) with k = rows of phi");
    for (py::ssize_t i = 0; i < k; ++i)
      require_input(g.data()[i] >= 0 && g.data()[i] <= 1,
                    "update_batch: discounts[" + std::to_string(i) + "] is outside [0, 1]");
    int done = 0;
    {
      py::gil_scoped_release release;
      for (py::ssize_t i = 0; i < k; ++i, ++done)
        if (!critic_->update(Eigen::Map<const Eigen::VectorXd>(p.data() + i * n, n), r.data()[i],
                             gamma_ * g.data()[i], Eigen::Map<const Eigen::VectorXd>(q.data() + i * n, n)))
          break;
    }
    return done;
  }

  double value(const py::handle& phi) const {
    const auto hold = guard_.hold();
    const int n = critic_->feature_dim();
    const auto p = real_vector(phi, n, "phi");
    return critic_->value(Eigen::Map<const Eigen::VectorXd>(p.data(), n));
  }

  py::object fault() const {
    const auto hold = guard_.hold();
    const NumericalFault& f = critic_->fault();
    if (!f) return py::none();
    py::dict d;
    d["kind"] = f.kind == NumericalFault::Kind::kSmallDenominator ? "small_denominator" : "non_finite";
    d["sample"] = f.sample;
    d["step"] = std::string(f.step);
    d["index"] = f.index;
    d["value"] = f.value;
    d["message"] = f.describe();
    return d;
  }

  Eigen::MatrixXd inverse() const {
    const auto hold = guard_.hold();
    if (auto* r = dynamic_cast<const RlstdCritic*>(critic_.get())) return r->inverse();
    if (auto* g = dynamic_cast<const GradientCorrectionCritic*>(critic_.get())) return g->inverse();
    throw py::type_error(std::string("critic '") + critic_->name() + "' keeps no inverse matrix");
  }

  Critic& critic() { return *critic_; }
  const Critic& critic() const { return *critic_; }
  double gamma() const { return gamma_; }
  /// The guard every method that touches the critic holds.
  ObjectGuard& guard() const { return guard_; }

 private:
  mutable ObjectGuard guard_;
  double gamma_;
  std::unique_ptr<Critic> critic_;
};

CriticParams critic_params(double xi, double min_denominator, const std::string& frrc_weight, double td_alpha0,
                           double td_alpha_c) {
  CriticParams p;
  ParamMap values{{"critic_xi", format_double(xi)},
                  {"critic_min_denominator", format_double(min_denominator)},
                  {"critic_td_alpha0", format_double(td_alpha0)},
                  {"critic_td_alpha_c", format_double(td_alpha_c)}};
  if (!frrc_weight.empty()) values["critic_frrc_weight"] = frrc_weight;
  return make_params<CriticParams>(values, "critic", p);
}

}  // namespace

void bind_critics(py::module_& m) {
  py::class_<PyCritic>(m, "Critic", "A linear critic V(s) = theta^T phi(s) (algorithms/critic.h).")
      .def(py::init([](const std::string& kind, int n, double gamma, double xi, double min_denominator,
                       const std::string& frrc_weight, double td_alpha0, double td_alpha_c) {
             return PyCritic(kind, n, gamma, critic_params(xi, min_denominator, frrc_weight, td_alpha0, td_alpha_c));
           }),
           py::arg("kind"), py::arg("n"), py::arg("gamma"), py::arg("xi") = CriticParams{}.xi,
           py::arg("min_denominator") = CriticParams{}.min_denominator, py::arg("frrc_weight") = "",
           py::arg("td_alpha0") = CriticParams{}.td_alpha0, py::arg("td_alpha_c") = CriticParams{}.td_alpha_c)
      .def("update", &PyCritic::update, py::arg("phi"), py::arg("reward"), py::arg("phi_next"),
           py::arg("discount") = 1.0,
           "One transition; bootstraps with gamma * discount (discount 0 at a terminal next state). False on a "
           "numerical fault.")
      .def("update_batch", &PyCritic::update_batch, py::arg("phi"), py::arg("rewards"), py::arg("phi_next"),
           py::arg("discounts"), "k transitions in order (rows); returns how many were applied before any fault.")
      .def("value", &PyCritic::value, py::arg("phi"), "V(phi) = theta^T phi.")
      .def(
          "reset",
          [](PyCritic& c) {
            const auto hold = c.guard().hold();
            c.critic().reset();
          },
          "Back to theta = 0, P = I / xi, no fault.")
      .def_property_readonly(
          "theta",
          [](const PyCritic& c) {
            const auto hold = c.guard().hold();
            return Eigen::VectorXd(c.critic().theta());
          },
          "Value weights theta (n), a copy.")
      .def_property_readonly(
          "weights",
          [](const PyCritic& c) {
            const auto hold = c.guard().hold();
            return Eigen::VectorXd(c.critic().weights());
          },
                             "Every learned parameter: [theta; w] (2n) for RC, RRC, FRRC; theta otherwise.")
      .def_property_readonly("inverse", &PyCritic::inverse, "P, the inverse of the state matrix (n x n or 2n x 2n).")
      .def_property_readonly("n", [](const PyCritic& c) { return c.critic().feature_dim(); }, "Feature dimension.")
      .def_property_readonly("gamma", &PyCritic::gamma, "Discount factor.")
      .def_property_readonly("name", [](const PyCritic& c) { return std::string(c.critic().name()); }, "Kind.")
      .def_property_readonly(
          "samples",
          [](const PyCritic& c) {
            const auto hold = c.guard().hold();
            return c.critic().samples();
          },
                             "Samples consumed since the last reset.")
      .def_property_readonly("fault", &PyCritic::fault, "None, or the recorded numerical fault as a dict.");
}

}  // namespace cipg::python
