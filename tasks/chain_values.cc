#include <limits>
#include <stdexcept>

#include "envs/chain_walk/chain_walk.h"
#include "tasks/task_table.h"

namespace cipg {

ValueErrors chain_value_errors(const Environment& env, const FeatureMap& features, const Critic& critic,
                               const Policy& policy, double gamma) {
  const auto* chain = dynamic_cast<const ChainWalk*>(&env);
  if (!chain) throw std::logic_error("chain_value_errors: not a chain walk");
  const ChainTabular model = chain->tabular();
  const int n = chain->params().num_states;
  const Eigen::VectorXd vstar = chain_optimal_value(model, gamma);
  Eigen::VectorXd v_hat(n), left(n), phi(features.dim()), probs(2);
  Eigen::VectorXd scratch(static_cast<Eigen::Index>(policy.scratch_size()));
  bool has_probabilities = true;
  for (int s = 1; s <= n; ++s) {
    const double obs = s;
    features.compute({&obs, 1}, phi);
    v_hat(s - 1) = critic.value(phi);
    has_probabilities = has_probabilities && policy.probabilities({&obs, 1}, {probs.data(), 2}, {scratch.data(), static_cast<size_t>(scratch.size())});
    left(s - 1) = probs(kChainLeft);
  }
  ValueErrors e;
  e.mse_vstar = (v_hat - vstar).squaredNorm() / n;
  if (!has_probabilities) {  // V^pi needs pi: a kind without probabilities reports no mse_vpi
    e.mse_vpi = std::numeric_limits<double>::quiet_NaN();
    return e;
  }
  const Eigen::VectorXd vpi = chain_policy_value(model, left, gamma);
  e.mse_vpi = (v_hat - vpi).squaredNorm() / n;
  e.action0_probability.assign(left.data(), left.data() + n);
  return e;
}

}  // namespace cipg
