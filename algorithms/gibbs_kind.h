#pragma once
// The paper's policy as a policy kind (algorithms/policy_kind.h): the Gibbs policy of
// algorithms/policy.h over a task's feature map,
//   pi(a|s) = softmax_a(phi(s)^T U),   U: n x m,
// with kind name "gibbs" and data {arrays: "u" (n x m)}; the features come from the experiment's
// configuration (PolicyContext::features). Its act_block is the SIMD path of the batched
// evaluation: the feature block, the logits and Highway's exp across lanes.

#include <memory>

#include "algorithms/policy.h"
#include "algorithms/policy_kind.h"

namespace cipg {

/// The registered name of the kind.
inline constexpr const char* kGibbsPolicyKind = "gibbs";

/// A Gibbs policy over a feature map, as a Policy.
class FeatureGibbsPolicy final : public Policy {
 public:
  /// The uniform policy (U = 0) over `features` and `num_actions` actions.
  FeatureGibbsPolicy(std::shared_ptr<const FeatureMap> features, int num_actions);
  /// The policy with parameters U (features->dim() x m).
  FeatureGibbsPolicy(std::shared_ptr<const FeatureMap> features, const Eigen::MatrixXd& u);

  /// The softmax over features (its parameters U are what learners ascend).
  const GibbsPolicy& gibbs() const { return gibbs_; }
  /// The same, mutable.
  GibbsPolicy& gibbs() { return gibbs_; }
  /// The feature map it is over.
  const FeatureMap& features() const { return *features_; }

  int num_actions() const override { return gibbs_.num_actions(); }
  /// phi (n) and pi (m), each starting on a 64-byte boundary of the scratch.
  size_t scratch_size() const override;
  int act(std::span<const double> obs, Rng& rng, std::span<double> scratch) const override;
  int mode(std::span<const double> obs, std::span<double> scratch) const override;
  bool probabilities(std::span<const double> obs, std::span<double> probs, std::span<double> scratch) const override;
  size_t block_scratch_size(int stride) const override;
  bool act_block(const ObservationBlock& obs, std::span<Rng> rngs, bool mode, std::span<int> actions,
                 std::span<double> scratch) const override;
  PolicyData data() const override;
  double parameter_norm() const override { return gibbs_.parameters().norm(); }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<FeatureGibbsPolicy>(*this); }

 private:
  std::shared_ptr<const FeatureMap> features_;
  GibbsPolicy gibbs_;
};

/// The registry entry of the kind (registered first, by policy_kind_registry()).
PolicyKindEntry gibbs_policy_kind();

}  // namespace cipg
