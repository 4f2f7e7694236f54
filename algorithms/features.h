#pragma once
// State feature maps phi(s) of the paper (SPEC.md section 5), behind one small interface.

#include <memory>
#include <span>
#include <string>

#include <Eigen/Dense>

#include "core/params.h"
#include "envs/environment.h"

namespace cipg {

/// A map from an observation (observation dim) to a feature vector phi (dim()).
class FeatureMap {
 public:
  virtual ~FeatureMap() = default;
  /// Number of features n.
  virtual int dim() const = 0;
  /// Writes phi(obs) (n) into `phi`; allocates nothing.
  virtual void compute(std::span<const double> obs, Eigen::Ref<Eigen::VectorXd> phi) const = 0;
};

/// Gaussian radial basis functions on a tensor grid of centres over a scaled observation,
/// optionally after a constant 1:
///   phi(s) = [1, exp(-||z - c_k||^2 / (2 sigma^2)) for every grid point c_k],  z_i = s_i / scale_i
/// The grid is the product of per-component centre lists (the last component varies fastest), so
/// the Gaussian factorises per axis: phi costs sum_i K_i exponentials instead of prod_i K_i.
class RbfFeatures final : public FeatureMap {
 public:
  /// Largest number of centres on one axis (compute() keeps the per-axis factors on the stack).
  static constexpr int kMaxCentersPerAxis = 64;

  /// Builds the map from per-component centre lists (in scaled coordinates) and scales (d each).
  RbfFeatures(std::vector<std::vector<double>> axis_centers, Eigen::VectorXd scale, double sigma, bool constant);

  int dim() const override { return num_centers_ + (constant_ ? 1 : 0); }
  void compute(std::span<const double> obs, Eigen::Ref<Eigen::VectorXd> phi) const override;

  /// Centres (K x d) in scaled coordinates, in feature order.
  Eigen::MatrixXd centers() const;
  /// Width sigma.
  double sigma() const { return sigma_; }

 private:
  std::vector<std::vector<double>> axis_centers_;
  Eigen::VectorXd inv_scale_;
  double sigma_;
  double inv_two_sigma_sq_;
  bool constant_;
  int num_centers_;
};

/// Parameters of the paper's feature maps (the grids are the paper's; widths and scales are named).
struct FeatureParams {
  double chain_sigma = 4.0;        ///< OPEN (sigma): unreadable in the OCR; 3-5 give the paper's magnitudes
  double pendulum_sigma = 0.5;     ///< [paper]
  double pendulum_theta_scale = 1.5707963267948966;  ///< theta normalised by pi/2 [paper + choice]
  double pendulum_rate_scale = 2.0;  ///< theta_dot normalised by 2 rad/s [choice]
  double car_sigma = 0.5;          ///< [paper]
  double car_position_scale = 1.0;  ///< x used raw: the centres span [-1.1, 0.4] [choice]
  double car_velocity_scale = 0.07; ///< v normalised by v_max [paper]

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// The paper's feature map for environment `spec.id`:
///   chain (n = N/2 + 2 = 12): [1, RBF centres s = 1, 3, ..., N + 1, width chain_sigma]
///   pendulum (n = 10): [1, 9 RBFs on {-0.5, 0, 0.5}^2 of (theta / (pi/2), theta_dot / 2)]
///   mountain_car (n = 13): [1, 12 RBFs on {-1.1, -0.6, -0.1, 0.4} x {-0.7, 0, 0.7} of (x, v / 0.07)]
/// Throws InputError for an environment without a feature map, or a chain too long for its grid.
std::unique_ptr<FeatureMap> make_feature_map(const EnvSpec& spec, const FeatureParams& params);

}  // namespace cipg
