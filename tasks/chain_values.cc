#include <stdexcept>

#include "envs/chain_walk/chain_walk.h"
#include "tasks/task_table.h"

namespace cipg {

ValueErrors chain_value_errors(const Environment& env, const FeatureMap& features, const Critic& critic,
                               const GibbsPolicy& policy, double gamma) {
  const auto* chain = dynamic_cast<const ChainWalk*>(&env);
  if (!chain) throw std::logic_error("chain_value_errors: not a chain walk");
  const ChainTabular model = chain->tabular();
  const int n = chain->params().num_states;
  const Eigen::VectorXd vstar = chain_optimal_value(model, gamma);
  Eigen::VectorXd v_hat(n), left(n), phi(features.dim()), probs(2);
  for (int s = 1; s <= n; ++s) {
    const double obs = s;
    features.compute({&obs, 1}, phi);
    v_hat(s - 1) = critic.value(phi);
    policy.probabilities(phi, probs);
    left(s - 1) = probs(kChainLeft);
  }
  const Eigen::VectorXd vpi = chain_policy_value(model, left, gamma);
  ValueErrors e;
  e.mse_vstar = (v_hat - vstar).squaredNorm() / n;
  e.mse_vpi = (v_hat - vpi).squaredNorm() / n;
  e.action0_probability.assign(left.data(), left.data() + n);
  return e;
}

}  // namespace cipg
