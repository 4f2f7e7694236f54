#pragma once
// The paper's evaluation protocol for episodic tasks: run the current policy (any Policy kind,
// algorithms/policy_kind.h) for a number of episodes (at most the environment's max_episode_steps
// each) and report mean steps, success and mean return.
//
// Episode e of an evaluation with seed `seed` draws its start state and noise from the stream
// derive_seed(seed, 2, e) and its actions from derive_seed(seed, 1, e), whichever way it is run:
// as a lane of a SIMD batch (envs/batch_env.h; the analytic car, pendulum and cart-pole), one
// after another on one environment, or spread over threads each with its own environment (the
// physics backends). On a SIMD batch the policy acts on the whole block of lanes where its kind
// has a block path (Policy::act_block: the Gibbs kind's SIMD features and softmax), and lane by
// lane otherwise. The statistics are sums over episodes in episode order, so they do not depend
// on the batch size or the number of threads; the batched path differs from the one-at-a-time
// path only by the rounding of the vector math (docs/determinism.md).

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "algorithms/features.h"
#include "algorithms/policy.h"
#include "algorithms/policy_kind.h"
#include "envs/batch_env.h"
#include "envs/environment.h"

namespace cipg {

/// Aggregate of evaluation episodes.
struct EpisodeStats {
  int episodes = 0;
  double mean_steps = 0;    ///< mean episode length (balancing steps, or steps to the goal)
  double success_rate = 0;  ///< fraction of successful episodes (see EnvSpec::goal)
  double mean_return = 0;   ///< mean undiscounted return
  bool interrupted = false; ///< stopped early by an interrupt (core/interrupt.h); the other fields are partial
  int faults = 0;           ///< episodes ended by a non-finite observation (StepResult::fault), counted as failures
  int first_fault_episode = -1;  ///< the first such episode (0-based), -1 if none
  int first_fault_step = -1;     ///< its step (1-based) at which the observation became non-finite
};

/// How the episodes of an evaluation are run (none of it changes which numbers an episode draws).
struct EvaluationOptions {
  bool batched = true;  ///< run the episodes as SIMD batches where the environment has one (else one at a time)
  int batch_size = 1024;  ///< most lanes of a batch; ended episodes hand their lane to the next episode
  int threads = 1;      ///< threads for environments without a SIMD batch (needs make_environment when > 1)
  /// Builds another copy of the evaluated environment, one per extra thread.
  std::function<std::unique_ptr<Environment>()> make_environment;
};

/// Evaluates policies on one environment, keeping its batch, extra environments and buffers between calls.
class PolicyEvaluator {
 public:
  /// An evaluator of episodes on `env` (kept by reference).
  explicit PolicyEvaluator(Environment& env, EvaluationOptions options = {});
  ~PolicyEvaluator();

  /// Runs `episodes` episodes of `policy` (sampled, or greedy: its mode) from start states drawn by
  /// the environment, episode e on the streams derive_seed(seed, 2, e) and derive_seed(seed, 1, e).
  /// Polls interrupt_requested() every 1024 steps (every batch step on the batched path) and
  /// returns early, with `interrupted` set, once it is true. Allocates nothing once it has
  /// evaluated a policy of the same sizes.
  EpisodeStats evaluate(const Policy& policy, int episodes, uint64_t seed, bool greedy);

 private:
  struct Outcome {
    int steps = 0;
    bool success = false;
    bool fault = false;
    double ret = 0;
  };
  bool run_one_at_a_time(Environment& env, const Policy& policy, std::span<double> scratch, int first, int stride,
                         int episodes, uint64_t seed, bool greedy);
  bool run_batched(const Policy& policy, int episodes, uint64_t seed, bool greedy);
  bool success(const StepResult& r) const;

  Environment& env_;
  EvaluationOptions options_;
  bool simd_ = false;                           // batched and the environment has a SIMD batch
  std::unique_ptr<BatchEnvironment> batch_;     // SIMD batch, or null
  std::vector<std::unique_ptr<Environment>> extra_envs_;  // one per extra thread
  std::vector<Outcome> outcomes_;               // per episode
  std::vector<Eigen::VectorXd> scratch_;        // per thread: the policy's scratch (Eigen-aligned)
  std::vector<double> block_;                   // the policy's block scratch
  std::vector<double> lane_obs_;                // one lane's observation (the lane-by-lane path)
  std::vector<int> actions_, episode_of_;       // per lane
  std::vector<Rng> action_rngs_;                // per lane
};

/// Runs `episodes` episodes of `policy` on `env` (see PolicyEvaluator::evaluate); a one-off
/// evaluator, so it allocates its batch and buffers on every call.
EpisodeStats evaluate_policy(Environment& env, const Policy& policy, int episodes, uint64_t seed, bool greedy,
                             const EvaluationOptions& options = {});
/// The same for the paper's policy: the Gibbs policy `policy` over `features` (gibbs_kind.h).
EpisodeStats evaluate_policy(Environment& env, const FeatureMap& features, const GibbsPolicy& policy, int episodes,
                             uint64_t seed, bool greedy, const EvaluationOptions& options = {});

}  // namespace cipg
