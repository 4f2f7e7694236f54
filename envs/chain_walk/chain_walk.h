#pragma once
// The chain walk of Lagoudakis & Parr (paper Sec. V.A): states 1..N in a row, actions left/right.
// The intended move happens with probability `success_probability`, otherwise the opposite move;
// moves past either end stay at the end. Reward `end_reward` at states 1 and N, either for the
// state entered (r_{t+1} = r(s_{t+1}), default) or for the state left (r(s_t), the LSPI code).
// No state is terminal; episodes end only by truncation.

#include <vector>

#include <Eigen/Dense>

#include "core/params.h"
#include "envs/environment.h"
#include "envs/registry.h"

namespace cipg {

/// Parameters of the chain walk; defaults reproduce the paper.
struct ChainParams {
  enum class RewardTiming { kEntered, kLeft };
  int num_states = 20;               ///< N [paper]
  double success_probability = 0.9;  ///< probability of the intended move [paper]
  double end_reward = 1.0;           ///< reward at states 1 and N [paper]
  RewardTiming reward_timing = RewardTiming::kEntered;  ///< OPEN (reward timing) [SPEC 5]
  int max_episode_steps = 100;       ///< truncation for rollouts [choice]

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// Exact tabular model: per action a, transition matrix P_a (N x N, rows sum to 1) and expected
/// reward R_a (N) of taking a in each state under the chosen reward timing.
struct ChainTabular {
  Eigen::MatrixXd transition[2];
  Eigen::VectorXd reward[2];
};

/// The chain walk environment (state = observation = [s], s in 1..N).
class ChainWalk final : public Environment {
 public:
  explicit ChainWalk(const ChainParams& params = {});

  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> state) const override { state[0] = state_; }
  void observe(std::span<double> observation) const override { observation[0] = state_; }
  void sample_state(Rng& rng, std::span<double> state) const override;
  void describe(Scene& scene) const override;

  /// The parameters this instance was built with.
  const ChainParams& params() const { return params_; }
  /// The exact tabular model of these parameters.
  ChainTabular tabular() const;

 protected:
  void sample_start_state(Rng& rng, std::span<double> state) const override;
  void write_state(std::span<const double> state) override { state_ = static_cast<int>(state[0]); }
  StepResult advance(int action) override;
  std::string check_state(std::span<const double> state) const override;

 private:
  ChainParams params_;
  EnvSpec spec_;
  int state_ = 1;
  int last_action_ = -1;
};

/// Action index of "left" and "right".
inline constexpr int kChainLeft = 0;
inline constexpr int kChainRight = 1;

/// Exact value V^pi (N) of a stochastic policy `left_probability` (N, P(left|s)) by solving
/// (I - gamma P_pi) V = R_pi.
Eigen::VectorXd chain_policy_value(const ChainTabular& model, const Eigen::VectorXd& left_probability,
                                   double gamma);

/// P(left|s) (N) of the optimal policy: left on the first half of the states, right on the rest.
Eigen::VectorXd chain_optimal_left_probability(int num_states);

/// V* (N): the value of the optimal policy.
Eigen::VectorXd chain_optimal_value(const ChainTabular& model, double gamma);

/// Appends the chain walk's registry entry to `entries` (envs/registry.cc).
void register_chain_walk(std::vector<EnvironmentEntry>& entries);

}  // namespace cipg
