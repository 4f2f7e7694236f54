#include "algorithms/gibbs_kind.h"

#include <stdexcept>
#include <string>

#include "core/error.h"

namespace cipg {
namespace {

// Doubles from the start of the scratch to its second region: n rounded up to 8 (64 bytes), so
// pi starts as aligned as phi (the scratch comes from an Eigen vector).
size_t second_region(int n) { return (static_cast<size_t>(n) + 7) / 8 * 8; }

}  // namespace

namespace {

std::shared_ptr<const FeatureMap> required(std::shared_ptr<const FeatureMap> features) {
  if (!features) throw std::invalid_argument("FeatureGibbsPolicy: a feature map is required");
  return features;
}

}  // namespace

FeatureGibbsPolicy::FeatureGibbsPolicy(std::shared_ptr<const FeatureMap> features, int num_actions)
    : features_(required(std::move(features))), gibbs_(features_->dim(), num_actions) {}

FeatureGibbsPolicy::FeatureGibbsPolicy(std::shared_ptr<const FeatureMap> features, const Eigen::MatrixXd& u)
    : features_(required(std::move(features))), gibbs_(static_cast<int>(u.rows()), static_cast<int>(u.cols())) {
  if (u.rows() != features_->dim())
    throw std::invalid_argument("FeatureGibbsPolicy: U has " + std::to_string(u.rows()) + " rows for " +
                                std::to_string(features_->dim()) + " features");
  gibbs_.parameters() = u;
}

size_t FeatureGibbsPolicy::scratch_size() const {
  return second_region(features_->dim()) + static_cast<size_t>(num_actions());
}

int FeatureGibbsPolicy::act(std::span<const double> obs, Rng& rng, std::span<double> scratch) const {
  const int n = features_->dim(), m = num_actions();
  Eigen::Map<Eigen::VectorXd> phi(scratch.data(), n);
  Eigen::Map<Eigen::VectorXd> probs(scratch.data() + second_region(n), m);
  features_->compute(obs, phi);
  gibbs_.probabilities(phi, probs);
  return GibbsPolicy::sample(probs, rng);
}

int FeatureGibbsPolicy::mode(std::span<const double> obs, std::span<double> scratch) const {
  Eigen::Map<Eigen::VectorXd> phi(scratch.data(), features_->dim());
  features_->compute(obs, phi);
  return gibbs_.greedy(phi);
}

bool FeatureGibbsPolicy::probabilities(std::span<const double> obs, std::span<double> probs,
                                       std::span<double> scratch) const {
  Eigen::Map<Eigen::VectorXd> phi(scratch.data(), features_->dim());
  features_->compute(obs, phi);
  gibbs_.probabilities(phi, Eigen::Map<Eigen::VectorXd>(probs.data(), num_actions()));
  return true;
}

// blocks: phi (n rows), pi (m rows), each `stride` apart, then the feature map's workspace
size_t FeatureGibbsPolicy::block_scratch_size(int stride) const {
  const auto s = static_cast<size_t>(stride);
  return (static_cast<size_t>(features_->dim()) + static_cast<size_t>(num_actions())) * s +
         features_->batch_workspace(stride);
}

bool FeatureGibbsPolicy::act_block(const ObservationBlock& obs, std::span<Rng> rngs, bool mode, std::span<int> actions,
                                   std::span<double> scratch) const {
  const int n = features_->dim(), m = num_actions(), stride = obs.stride;
  double* phi = scratch.data();
  double* probs = phi + static_cast<size_t>(n) * static_cast<size_t>(stride);
  double* work = probs + static_cast<size_t>(m) * static_cast<size_t>(stride);
  features_->compute_batch(obs.rows, obs.count, stride, phi, work);
  if (mode) {
    gibbs_.greedy_batch(phi, stride, obs.count, actions.data(), probs);
  } else {
    gibbs_.probabilities_batch(phi, stride, obs.count, probs);
    for (int i = 0; i < obs.count; ++i)
      actions[static_cast<size_t>(i)] = GibbsPolicy::sample_lane(probs, stride, m, i, rngs[static_cast<size_t>(i)]);
  }
  return true;
}

PolicyData FeatureGibbsPolicy::data() const {
  PolicyData d;
  d.kind = kGibbsPolicyKind;
  d.arrays.emplace_back("u", gibbs_.parameters());
  return d;
}

PolicyKindEntry gibbs_policy_kind() {
  PolicyKindEntry e;
  e.name = kGibbsPolicyKind;
  e.summary = "linear softmax over the task's features: pi(a|s) = softmax_a(phi(s)^T U) (the paper's actor)";
  e.make = [](const PolicyData& data, const PolicyContext& context) -> std::unique_ptr<Policy> {
    const Eigen::MatrixXd* u = data.array("u");
    require_input(u != nullptr, "a gibbs policy needs its parameter array 'u'");
    require_input(context.features && context.env, "a gibbs policy needs the experiment's features and environment");
    const int n = context.features->dim(), m = context.env->num_actions();
    require_input(u->rows() == n && u->cols() == m,
                  "a gibbs policy of " + context.env->id + " needs a " + std::to_string(n) + " x " + std::to_string(m) +
                      " parameter matrix; this one is " + std::to_string(u->rows()) + " x " +
                      std::to_string(u->cols()));
    require_input(data.settings.empty(), "a gibbs policy has no settings");
    return std::make_unique<FeatureGibbsPolicy>(context.features, *u);
  };
  return e;
}

}  // namespace cipg
