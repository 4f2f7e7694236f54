#include "algorithms/features.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace cipg {

RbfFeatures::RbfFeatures(std::vector<std::vector<double>> axis_centers, Eigen::VectorXd scale, double sigma,
                         bool constant)
    : axis_centers_(std::move(axis_centers)),
      inv_scale_(scale.cwiseInverse()),
      sigma_(sigma),
      inv_two_sigma_sq_(1.0 / (2.0 * sigma * sigma)),
      constant_(constant),
      num_centers_(1) {
  if (static_cast<Eigen::Index>(axis_centers_.size()) != inv_scale_.size() || axis_centers_.empty() ||
      axis_centers_.size() > 4)
    throw std::logic_error("RbfFeatures: need 1 to 4 axes, one scale per axis");
  for (const auto& axis : axis_centers_) {
    if (axis.empty() || axis.size() > kMaxCentersPerAxis)
      throw std::logic_error("RbfFeatures: 1 to " + std::to_string(kMaxCentersPerAxis) + " centres per axis");
    num_centers_ *= static_cast<int>(axis.size());
  }
}

Eigen::MatrixXd RbfFeatures::centers() const {
  const int d = static_cast<int>(axis_centers_.size());
  Eigen::MatrixXd c(num_centers_, d);
  for (int k = 0; k < num_centers_; ++k) {
    int rest = k;
    for (int i = d - 1; i >= 0; --i) {
      const int size = static_cast<int>(axis_centers_[static_cast<size_t>(i)].size());
      c(k, i) = axis_centers_[static_cast<size_t>(i)][static_cast<size_t>(rest % size)];
      rest /= size;
    }
  }
  return c;
}

void RbfFeatures::compute(std::span<const double> obs, Eigen::Ref<Eigen::VectorXd> phi) const {
  // per-axis factors g_i[k] = exp(-(z_i - c_ik)^2 / (2 sigma^2)); phi = products over the grid
  const size_t d = axis_centers_.size();
  double factors[4][kMaxCentersPerAxis];
  for (size_t i = 0; i < d; ++i) {
    const double z = obs[i] * inv_scale_(static_cast<Eigen::Index>(i));
    const auto& axis = axis_centers_[i];
    for (size_t k = 0; k < axis.size(); ++k) {
      const double diff = z - axis[k];
      factors[i][k] = std::exp(-diff * diff * inv_two_sigma_sq_);
    }
  }
  Eigen::Index out = 0;
  if (constant_) phi(out++) = 1.0;
  if (d == 1) {
    for (size_t k = 0; k < axis_centers_[0].size(); ++k) phi(out++) = factors[0][k];
  } else if (d == 2) {
    for (size_t a = 0; a < axis_centers_[0].size(); ++a)
      for (size_t b = 0; b < axis_centers_[1].size(); ++b) phi(out++) = factors[0][a] * factors[1][b];
  } else {
    for (int k = 0; k < num_centers_; ++k) {
      int rest = k;
      double v = 1;
      for (size_t i = d; i-- > 0;) {
        const int size = static_cast<int>(axis_centers_[i].size());
        v *= factors[i][rest % size];
        rest /= size;
      }
      phi(out++) = v;
    }
  }
}

void FeatureParams::bind(ParamList& p) {
  p.real("chain_sigma", chain_sigma, "states", "RBF width of the chain features (OPEN in the paper)", {1e-3, 1e3});
  p.real("pendulum_sigma", pendulum_sigma, "", "RBF width of the pendulum features", {1e-3, 1e3});
  p.real("pendulum_theta_scale", pendulum_theta_scale, "rad", "theta normalisation", {1e-6, 1e3});
  p.real("pendulum_rate_scale", pendulum_rate_scale, "rad/s", "theta_dot normalisation", {1e-6, 1e3});
  p.real("car_sigma", car_sigma, "", "RBF width of the mountain-car features", {1e-3, 1e3});
  p.real("car_position_scale", car_position_scale, "unit", "x normalisation", {1e-6, 1e3});
  p.real("car_velocity_scale", car_velocity_scale, "unit/step", "v normalisation", {1e-9, 1e3});
}

std::unique_ptr<FeatureMap> make_feature_map(const EnvSpec& spec, const FeatureParams& params) {
  if (spec.id == "chain") {
    const int n_states = static_cast<int>(spec.state.high[0]);
    std::vector<double> centers;  // 1, 3, ..., N + 1
    for (int c = 1; c <= n_states + 1; c += 2) centers.push_back(c);
    require_input(centers.size() <= RbfFeatures::kMaxCentersPerAxis,
                  "chain features: num_states = " + std::to_string(n_states) + " gives " +
                      std::to_string(centers.size()) + " RBF centres (N/2 + 1); at most " +
                      std::to_string(RbfFeatures::kMaxCentersPerAxis) + " are supported, i.e. num_states <= " +
                      std::to_string(2 * RbfFeatures::kMaxCentersPerAxis - 1));
    return std::make_unique<RbfFeatures>(std::vector<std::vector<double>>{centers}, Eigen::VectorXd::Ones(1),
                                         params.chain_sigma, true);
  }
  if (spec.id == "pendulum") {
    return std::make_unique<RbfFeatures>(std::vector<std::vector<double>>{{-0.5, 0.0, 0.5}, {-0.5, 0.0, 0.5}},
                                         Eigen::Vector2d(params.pendulum_theta_scale, params.pendulum_rate_scale),
                                         params.pendulum_sigma, true);
  }
  if (spec.id == "mountain_car") {
    return std::make_unique<RbfFeatures>(std::vector<std::vector<double>>{{-1.1, -0.6, -0.1, 0.4}, {-0.7, 0.0, 0.7}},
                                         Eigen::Vector2d(params.car_position_scale, params.car_velocity_scale),
                                         params.car_sigma, true);
  }
  throw InputError("no feature map for environment '" + spec.id + "'; valid: chain, pendulum, mountain_car");
}

}  // namespace cipg
