#pragma once
// The paper's evaluation protocol for episodic tasks: run the current policy for a number of
// episodes (at most the environment's max_episode_steps each) and report mean steps and success.

#include <cstdint>

#include "algorithms/features.h"
#include "algorithms/policy.h"
#include "envs/environment.h"

namespace cipg {

/// Aggregate of evaluation episodes.
struct EpisodeStats {
  int episodes = 0;
  double mean_steps = 0;    ///< mean episode length (balancing steps, or steps to the goal)
  double success_rate = 0;  ///< fraction of successful episodes (see EnvSpec::goal)
  double mean_return = 0;   ///< mean undiscounted return
  bool interrupted = false; ///< stopped early by an interrupt (core/interrupt.h); the other fields are partial
};

/// Runs `episodes` episodes of pi_u from start states drawn by the environment (its RNG reseeded
/// from `seed`), with actions sampled from pi_u (or greedy). Allocates only its work buffers.
/// Polls interrupt_requested() every 1024 steps and returns early, with `interrupted` set, once it
/// is true.
EpisodeStats evaluate_policy(Environment& env, const FeatureMap& features, const GibbsPolicy& policy, int episodes,
                             uint64_t seed, bool greedy);

}  // namespace cipg
