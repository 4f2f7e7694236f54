#include "algorithms/evaluation.h"

#include <vector>

#include "core/interrupt.h"

namespace cipg {

EpisodeStats evaluate_policy(Environment& env, const FeatureMap& features, const GibbsPolicy& policy, int episodes,
                             uint64_t seed, bool greedy) {
  const EnvSpec& spec = env.spec();
  std::vector<double> obs(static_cast<size_t>(spec.observation.dim()));
  Eigen::VectorXd phi(features.dim()), probs(spec.num_actions());
  Rng action_rng(derive_seed(seed, 1));
  env.seed(derive_seed(seed, 2));
  EpisodeStats stats;
  stats.episodes = episodes;
  long long total_steps = 0;
  int successes = 0;
  double total_return = 0;
  InterruptPoll<1024> poll;  // every 1024 steps, across episodes
  for (int e = 0; e < episodes; ++e) {
    env.reset(obs);
    StepResult r;
    int steps = 0;
    do {
      features.compute(obs, phi);
      int action;
      if (greedy) {
        action = policy.greedy(phi);
      } else {
        policy.probabilities(phi, probs);
        action = GibbsPolicy::sample(probs, action_rng);
      }
      r = env.step(action, obs);
      total_return += r.reward;
      ++steps;
      if (poll.poll()) {
        stats.interrupted = true;
        return stats;
      }
    } while (!r.done());
    total_steps += steps;
    if ((spec.goal == EnvSpec::Goal::kSurvive && r.truncated) || (spec.goal == EnvSpec::Goal::kReach && r.terminated))
      ++successes;
  }
  if (episodes > 0) {
    stats.mean_steps = static_cast<double>(total_steps) / episodes;
    stats.success_rate = static_cast<double>(successes) / episodes;
    stats.mean_return = total_return / episodes;
  }
  return stats;
}

}  // namespace cipg
