#include "algorithms/features.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "algorithms/batch_kernels.h"
#include "core/error.h"

namespace cipg {

RbfFeatures::RbfFeatures(std::vector<std::vector<double>> axis_centers, Eigen::VectorXd scale, double sigma,
                         bool constant, std::vector<int> components)
    : axis_centers_(std::move(axis_centers)),
      components_(std::move(components)),
      inv_scale_(scale.cwiseInverse()),
      sigma_(sigma),
      inv_two_sigma_sq_(1.0 / (2.0 * sigma * sigma)),
      constant_(constant),
      num_centers_(1) {
  if (static_cast<Eigen::Index>(axis_centers_.size()) != inv_scale_.size() || axis_centers_.empty() ||
      axis_centers_.size() > kMaxAxes)
    throw std::logic_error("RbfFeatures: need 1 to kMaxAxes axes, one scale per axis");
  if (components_.empty())
    for (size_t i = 0; i < axis_centers_.size(); ++i) components_.push_back(static_cast<int>(i));
  if (components_.size() != axis_centers_.size())
    throw std::logic_error("RbfFeatures: one observation component per axis");
  uint64_t count = 1;  // <= 64^6 = 2^36: no 64-bit overflow
  std::string sizes;
  for (const auto& axis : axis_centers_) {
    if (axis.empty() || axis.size() > kMaxCentersPerAxis)
      throw std::logic_error("RbfFeatures: 1 to " + std::to_string(kMaxCentersPerAxis) + " centres per axis");
    count *= axis.size();
    sizes += (sizes.empty() ? "" : " x ") + std::to_string(axis.size());
  }
  const uint64_t features = count + (constant_ ? 1 : 0);
  if (features > static_cast<uint64_t>(kMaxFeatures))
    throw InputError("RBF features: a grid of " + sizes + " centres has " + std::to_string(features) +
                     " features; at most " + std::to_string(kMaxFeatures) + " are supported (fewer centres or axes)");
  num_centers_ = static_cast<int>(count);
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
  double factors[kMaxAxes][kMaxCentersPerAxis];
  for (size_t i = 0; i < d; ++i) {
    const double z = obs[static_cast<size_t>(components_[i])] * inv_scale_(static_cast<Eigen::Index>(i));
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

size_t FeatureMap::batch_workspace(int) const { return static_cast<size_t>(dim()); }

void FeatureMap::compute_batch(std::span<const double* const> obs, int count, int stride, double* phi,
                               double* work) const {
  double lane_obs[16];
  const size_t components = std::min<size_t>(obs.size(), 16);
  const int n = dim();
  Eigen::Map<Eigen::VectorXd> lane_phi(work, n);
  for (int i = 0; i < count; ++i) {
    for (size_t c = 0; c < components; ++c) lane_obs[c] = obs[c][i];
    compute(std::span<const double>(lane_obs, components), lane_phi);
    for (int k = 0; k < n; ++k) phi[static_cast<long>(k) * stride + i] = lane_phi(k);
  }
}

size_t RbfFeatures::batch_workspace(int stride) const {
  size_t rows = 0;
  for (const auto& axis : axis_centers_) rows += axis.size();
  return rows * static_cast<size_t>(stride);
}

void RbfFeatures::compute_batch(std::span<const double* const> obs, int count, int stride, double* phi,
                                double* work) const {
  const size_t d = axis_centers_.size();
  const auto row = [stride](double* block, size_t r) { return block + static_cast<long>(r) * stride; };
  // per-axis factor rows (axis i's first row in factors[i]), then their products over the grid
  double* factors[kMaxAxes];
  size_t used = 0;
  for (size_t i = 0; i < d; ++i) {
    factors[i] = row(work, used);
    const auto& axis = axis_centers_[i];
    batch_kernels::rbf_factors(obs[static_cast<size_t>(components_[i])], inv_scale_(static_cast<Eigen::Index>(i)),
                               axis.data(), static_cast<int>(axis.size()), inv_two_sigma_sq_, factors[i], stride, count);
    used += axis.size();
  }
  size_t out = 0;
  if (constant_) std::fill(phi, phi + count, 1.0), ++out;
  for (int k = 0; k < num_centers_; ++k, ++out) {
    // v = f_{d-1} * f_{d-2} * ... * f_0 (the last axis varies fastest), in compute()'s order
    int rest = k;
    const int last_size = static_cast<int>(axis_centers_[d - 1].size());
    double* target = row(phi, out);
    const double* first = row(factors[d - 1], static_cast<size_t>(rest % last_size));
    rest /= last_size;
    if (d == 1) {
      std::copy(first, first + count, target);
      continue;
    }
    if (d == 2) {  // compute() forms f_0[a] * f_1[b]; the product commutes, so this is the same value
      batch_kernels::multiply_rows(row(factors[0], static_cast<size_t>(rest)), first, target, count);
      continue;
    }
    std::copy(first, first + count, target);
    for (size_t i = d - 1; i-- > 0;) {
      const int size = static_cast<int>(axis_centers_[i].size());
      batch_kernels::multiply_rows(target, row(factors[i], static_cast<size_t>(rest % size)), target, count);
      rest /= size;
    }
  }
}

void FeatureLayout::bind(ParamList& p) {
  if (!sigma_param.empty()) p.real(sigma_param, sigma, sigma_unit, sigma_doc, {1e-3, 1e3});
  for (RbfAxis& axis : axes) {
    if (!axis.scale_param.empty()) p.real(axis.scale_param, axis.scale, axis.scale_unit, axis.scale_doc, {1e-9, 1e3});
    if (!axis.offset_param.empty()) p.real(axis.offset_param, axis.offset, axis.scale_unit, axis.offset_doc, {-1e3, 1e3});
  }
}

std::unique_ptr<FeatureMap> make_feature_map(const FeatureLayout& layout, const EnvSpec& spec) {
  require_input(!layout.axes.empty() && static_cast<int>(layout.axes.size()) <= RbfFeatures::kMaxAxes,
                spec.id + " features: the layout has " + std::to_string(layout.axes.size()) + " axes; expected 1 to " +
                    std::to_string(RbfFeatures::kMaxAxes));
  std::vector<std::vector<double>> centers;
  std::vector<int> components;
  Eigen::VectorXd scale(static_cast<Eigen::Index>(layout.axes.size()));
  for (size_t i = 0; i < layout.axes.size(); ++i) {
    const RbfAxis& axis = layout.axes[i];
    require_input(axis.component >= 0 && axis.component < spec.observation.dim(),
                  spec.id + " features: axis " + std::to_string(i) + " reads observation component " +
                      std::to_string(axis.component) + "; the observation has " +
                      std::to_string(spec.observation.dim()) + " components");
    std::vector<double> c = axis.centers;
    if (axis.grid_step > 0) {
      const auto component = static_cast<size_t>(axis.component);
      const double low = spec.observation.low[component];
      const double last = spec.observation.high[component] + axis.grid_beyond_high;
      c.clear();
      for (double x = low; x <= last && c.size() <= RbfFeatures::kMaxCentersPerAxis; x += axis.grid_step)
        c.push_back(x);
      const double count = std::floor((last - low) / axis.grid_step) + 1;
      const std::string bound = axis.grid_bound_param.empty() ? spec.observation.names[component] + "'s high bound"
                                                               : axis.grid_bound_param;
      // the largest high bound whose grid still fits: low + step * kMax - beyond, exclusive
      const double largest = std::ceil(low + axis.grid_step * RbfFeatures::kMaxCentersPerAxis - axis.grid_beyond_high) - 1;
      require_input(count <= RbfFeatures::kMaxCentersPerAxis,
                    spec.id + " features: " + bound + " = " + format_double(spec.observation.high[component]) +
                        " gives " + format_double(count) + " RBF centres (every " + format_double(axis.grid_step) +
                        " from " + format_double(low) + " to " + format_double(last) + "); at most " +
                        std::to_string(RbfFeatures::kMaxCentersPerAxis) + " are supported, i.e. " + bound +
                        " <= " + format_double(largest));
    }
    require_input(!c.empty() && c.size() <= RbfFeatures::kMaxCentersPerAxis,
                  spec.id + " features: axis " + std::to_string(i) + " has " + std::to_string(c.size()) +
                      " centres; expected 1 to " + std::to_string(RbfFeatures::kMaxCentersPerAxis));
    // ||(obs - offset) / scale - c|| = ||obs / scale - (c + offset / scale)||: the offset moves the
    // centres (exactly nothing when it is 0), so the kernels stay z = obs / scale
    for (double& x : c) x += axis.offset / axis.scale;
    centers.push_back(std::move(c));
    components.push_back(axis.component);
    scale(static_cast<Eigen::Index>(i)) = axis.scale;
  }
  return std::make_unique<RbfFeatures>(std::move(centers), scale, layout.sigma, layout.constant,
                                       std::move(components));
}

}  // namespace cipg
