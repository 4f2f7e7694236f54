#pragma once
// State feature maps phi(s) behind one small interface, and the layouts tasks declare them by.

#include <memory>
#include <span>
#include <string>
#include <vector>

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
  /// Doubles of scratch compute_batch needs for blocks of `stride` lanes.
  virtual size_t batch_workspace(int stride) const;
  /// Writes phi of lanes [0, count) into the feature block `phi` (dim() rows, `stride` apart) from
  /// observation rows `obs` (obs[c][i] = component c of lane i, rows padded to `stride`, a multiple
  /// of 16); `work` holds batch_workspace(stride) doubles. Allocates nothing. The default computes
  /// lane by lane with compute().
  virtual void compute_batch(std::span<const double* const> obs, int count, int stride, double* phi,
                             double* work) const;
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
  /// Largest number of axes.
  static constexpr int kMaxAxes = 6;
  /// Largest feature dimension (centres, plus the constant): a critic keeps n x n (RLSTD) or
  /// 2n x 2n matrices, 512 MB at this size. The grid's size is a product of the axes' sizes (64^6
  /// overflows an int), computed in 64 bits and checked against this before anything is built.
  static constexpr int kMaxFeatures = 4096;

  /// Builds the map from per-axis centre lists (in scaled coordinates), scales (d each) and the
  /// observation component of each axis (default: component i for axis i); throws InputError if
  /// the grid has more than kMaxFeatures features.
  RbfFeatures(std::vector<std::vector<double>> axis_centers, Eigen::VectorXd scale, double sigma, bool constant,
              std::vector<int> components = {});

  int dim() const override { return num_centers_ + (constant_ ? 1 : 0); }
  void compute(std::span<const double> obs, Eigen::Ref<Eigen::VectorXd> phi) const override;
  size_t batch_workspace(int stride) const override;
  /// SIMD across lanes (Highway exp, at most 1 ulp from libm's), the grid products in compute()'s order.
  void compute_batch(std::span<const double* const> obs, int count, int stride, double* phi,
                     double* work) const override;

  /// Centres (K x d) in scaled coordinates, in feature order.
  Eigen::MatrixXd centers() const;
  /// Width sigma.
  double sigma() const { return sigma_; }

 private:
  std::vector<std::vector<double>> axis_centers_;
  std::vector<int> components_;
  Eigen::VectorXd inv_scale_;
  double sigma_;
  double inv_two_sigma_sq_;
  bool constant_;
  int num_centers_;
};

/// One observation axis of an RBF grid: which observation component, its normalisation and centres.
///   z = (obs[component] - offset) / scale; centres are `centers`, or, when `grid_step` > 0, every
///   `grid_step` from the observation box's low bound through its high bound plus `grid_beyond_high`.
struct RbfAxis {
  int component = 0;               ///< index into the observation
  std::vector<double> centers;     ///< centres in scaled coordinates (unless grid_step > 0)
  double grid_step = 0;            ///< > 0: centres spaced on the observation box instead
  double grid_beyond_high = 0;     ///< how far past the box's high bound the grid reaches
  std::string grid_bound_param;    ///< the environment parameter that sets the high bound (for messages)
  double scale = 1;                ///< normalisation of the component
  std::string scale_param;         ///< parameter name of `scale` ("" = fixed)
  double offset = 0;               ///< subtracted before scaling (same unit as `scale`)
  std::string offset_param;        ///< parameter name of `offset` ("" = fixed)
  std::string offset_doc;          ///< one line for listings
  std::string scale_unit;          ///< unit of `scale`
  std::string scale_doc;           ///< one line for listings
};

/// The feature layout of a task: Gaussian RBFs on a tensor grid over some observation axes, with a
/// constant feature first; the named width and scales are parameters of every experiment on it.
struct FeatureLayout {
  std::vector<RbfAxis> axes;       ///< 1 to RbfFeatures::kMaxAxes axes
  double sigma = 1;                ///< RBF width in scaled coordinates
  std::string sigma_param;         ///< parameter name of `sigma` ("" = fixed)
  std::string sigma_unit;          ///< unit of `sigma`
  std::string sigma_doc;           ///< one line for listings
  bool constant = true;            ///< prepend the constant feature 1

  /// Registers the named width and scales for listing, validation and assignment.
  void bind(ParamList& p);
};

/// The feature map of `layout` for an environment described by `spec`:
///   phi(s) = [1, exp(-||z - c_k||^2 / (2 sigma^2)) for every grid point c_k]
/// Throws InputError when an axis names no observation component or its grid is too large.
std::unique_ptr<FeatureMap> make_feature_map(const FeatureLayout& layout, const EnvSpec& spec);

}  // namespace cipg
