#include "algorithms/features.h"

#include <cmath>

#include "core/error.h"

namespace cipg {

RbfFeatures::RbfFeatures(Eigen::MatrixXd centers, Eigen::VectorXd scale, double sigma, bool constant)
    : centers_(std::move(centers)),
      inv_scale_(scale.cwiseInverse()),
      sigma_(sigma),
      inv_two_sigma_sq_(1.0 / (2.0 * sigma * sigma)),
      constant_(constant) {
  if (centers_.cols() != inv_scale_.size() || centers_.cols() > 8)
    throw std::logic_error("RbfFeatures: centre and scale dimensions disagree (or exceed 8)");
}

void RbfFeatures::compute(std::span<const double> obs, Eigen::Ref<Eigen::VectorXd> phi) const {
  const int d = static_cast<int>(centers_.cols());
  double z[8];
  for (int i = 0; i < d; ++i) z[i] = obs[static_cast<size_t>(i)] * inv_scale_(i);
  int out = 0;
  if (constant_) phi(out++) = 1.0;
  for (Eigen::Index k = 0; k < centers_.rows(); ++k) {
    double dist_sq = 0;
    for (int i = 0; i < d; ++i) {
      const double diff = z[i] - centers_(k, i);
      dist_sq += diff * diff;
    }
    phi(out++) = std::exp(-dist_sq * inv_two_sigma_sq_);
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
    const int k = n_states / 2 + 1;  // centres 1, 3, ..., N + 1
    Eigen::MatrixXd centers(k, 1);
    for (int i = 0; i < k; ++i) centers(i, 0) = 1 + 2 * i;
    return std::make_unique<RbfFeatures>(centers, Eigen::VectorXd::Ones(1), params.chain_sigma, true);
  }
  if (spec.id == "pendulum") {
    Eigen::MatrixXd centers(9, 2);
    int row = 0;
    for (double a : {-0.5, 0.0, 0.5})
      for (double b : {-0.5, 0.0, 0.5}) centers.row(row++) << a, b;
    return std::make_unique<RbfFeatures>(
        centers, Eigen::Vector2d(params.pendulum_theta_scale, params.pendulum_rate_scale), params.pendulum_sigma, true);
  }
  if (spec.id == "mountain_car") {
    Eigen::MatrixXd centers(12, 2);
    int row = 0;
    for (double a : {-1.1, -0.6, -0.1, 0.4})
      for (double b : {-0.7, 0.0, 0.7}) centers.row(row++) << a, b;
    return std::make_unique<RbfFeatures>(
        centers, Eigen::Vector2d(params.car_position_scale, params.car_velocity_scale), params.car_sigma, true);
  }
  throw InputError("no feature map for environment '" + spec.id + "'; valid: chain, pendulum, mountain_car");
}

}  // namespace cipg
