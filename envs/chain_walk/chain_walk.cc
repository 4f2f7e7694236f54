#include "envs/chain_walk/chain_walk.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace cipg {

void ChainParams::bind(ParamList& p) {
  p.integer("num_states", num_states, "", "number of states N (rewards at 1 and N)", {2, 10000});
  p.real("success_probability", success_probability, "", "probability that the intended move happens", {0, 1});
  p.real("end_reward", end_reward, "", "reward at states 1 and N", {-1e6, 1e6});
  p.enumeration("reward_timing", reward_timing, {"entered", "left"},
                "reward of the state entered (r_{t+1}, paper) or of the state left (LSPI code)");
  p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit of an episode", {1, 100000000});
}

ChainWalk::ChainWalk(const ChainParams& params) : params_(params) {
  const double n = params_.num_states;
  spec_.id = "chain";
  spec_.backend = "analytic";
  spec_.state = {{"s"}, {""}, {1}, {n}};
  spec_.observation = spec_.state;
  spec_.action_names = {"left", "right"};
  spec_.input_name = "move";
  spec_.input_unit = "";
  spec_.max_episode_steps = params_.max_episode_steps;
}

std::string ChainWalk::check_state(std::span<const double> state) const {
  if (state[0] != std::floor(state[0])) return "chain state s = " + format_double(state[0]) + " is not an integer";
  return "";
}

void ChainWalk::sample_state(Rng& rng, std::span<double> state) const {
  state[0] = 1 + rng.uniform_int(params_.num_states);
}

void ChainWalk::sample_start_state(Rng& rng, std::span<double> state) const { sample_state(rng, state); }

StepResult ChainWalk::advance(int action) {
  const int n = params_.num_states;
  const bool intended = rng().bernoulli(params_.success_probability);
  const int direction = ((action == kChainRight) == intended) ? +1 : -1;
  const int left_state = state_;
  state_ = std::clamp(state_ + direction, 1, n);
  last_action_ = action;
  const int rewarded = params_.reward_timing == ChainParams::RewardTiming::kEntered ? state_ : left_state;
  StepResult r;
  r.reward = (rewarded == 1 || rewarded == n) ? params_.end_reward : 0.0;
  r.applied_input = direction;
  return r;
}

void ChainWalk::describe(Scene& scene) const {
  const int n = params_.num_states;
  scene.view_min = {0.0, -1.6};
  scene.view_max = {n + 1.0, 1.6};
  const Color ink{0.35f, 0.35f, 0.4f, 1};
  const bool numbered = n <= 40;  // state numbers stay legible up to this many states
  scene.rect({(n + 1) / 2.0, 0}, {(n - 1) / 2.0, 0.04}, 0, {0.55f, 0.55f, 0.6f, 1});
  for (int s = 1; s <= n; ++s) {
    const bool rewarding = (s == 1 || s == n);
    Color c = rewarding ? Color{0.95f, 0.75f, 0.15f, 1} : Color{0.8f, 0.82f, 0.86f, 1};
    scene.circle({double(s), 0}, 0.36, c);
    if (numbered) scene.label({double(s), -0.8}, std::to_string(s), 0.3, ink, 0.5);
    if (rewarding) {
      char text[32];
      std::snprintf(text, sizeof text, "%+g", params_.end_reward);
      scene.label({double(s), 0.6}, text, 0.3, ink, 0.5);
    }
  }
  scene.circle({double(state_), 0}, 0.26, {0.85f, 0.2f, 0.2f, 1});
  if (last_action_ >= 0) {
    const double dir = last_action_ == kChainRight ? 1.0 : -1.0;
    scene.arrow({state_ + 0.0, 1.0}, {state_ + 0.8 * dir, 1.0}, 0.08, {0.2f, 0.3f, 0.8f, 1});
  }
}

ChainTabular ChainWalk::tabular() const {
  const int n = params_.num_states;
  const double p = params_.success_probability;
  ChainTabular m;
  Eigen::VectorXd state_reward = Eigen::VectorXd::Zero(n);
  state_reward(0) = params_.end_reward;
  state_reward(n - 1) = params_.end_reward;
  for (int a = 0; a < 2; ++a) {
    m.transition[a] = Eigen::MatrixXd::Zero(n, n);
    const int intended = (a == kChainRight) ? +1 : -1;
    for (int s = 0; s < n; ++s) {
      m.transition[a](s, std::clamp(s + intended, 0, n - 1)) += p;
      m.transition[a](s, std::clamp(s - intended, 0, n - 1)) += 1 - p;
    }
    if (params_.reward_timing == ChainParams::RewardTiming::kEntered) {
      m.reward[a] = m.transition[a] * state_reward;
    } else {
      m.reward[a] = state_reward;
    }
  }
  return m;
}

Eigen::VectorXd chain_policy_value(const ChainTabular& model, const Eigen::VectorXd& left_probability,
                                   double gamma) {
  const auto n = left_probability.size();
  Eigen::MatrixXd p_pi = left_probability.asDiagonal() * model.transition[kChainLeft];
  p_pi += (Eigen::VectorXd::Ones(n) - left_probability).asDiagonal() * model.transition[kChainRight];
  Eigen::VectorXd r_pi = left_probability.cwiseProduct(model.reward[kChainLeft]) +
                         (Eigen::VectorXd::Ones(n) - left_probability).cwiseProduct(model.reward[kChainRight]);
  Eigen::MatrixXd a = Eigen::MatrixXd::Identity(n, n) - gamma * p_pi;
  return a.partialPivLu().solve(r_pi);
}

Eigen::VectorXd chain_optimal_left_probability(int num_states) {
  Eigen::VectorXd left(num_states);
  for (int s = 0; s < num_states; ++s) left(s) = (2 * s < num_states) ? 1.0 : 0.0;
  return left;
}

Eigen::VectorXd chain_optimal_value(const ChainTabular& model, double gamma) {
  return chain_policy_value(model, chain_optimal_left_probability(static_cast<int>(model.reward[0].size())), gamma);
}

void register_chain_walk(std::vector<EnvironmentEntry>& entries) {
  entries.push_back(environment_entry<ChainParams, ChainWalk>(
      "chain", "analytic", "20-state chain walk (Lagoudakis & Parr), exact tabular model", {{"success_probability", "1"}}));
}

}  // namespace cipg
