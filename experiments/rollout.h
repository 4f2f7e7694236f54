#pragma once
// One episode of an environment under a scripted or policy-driven action source, as a CSV trajectory.

#include <functional>
#include <ostream>
#include <span>
#include <vector>

#include "envs/environment.h"

namespace cipg {

/// Chooses the action at `step` (0-based) from observation `obs`.
using ActionSource = std::function<int(std::span<const double> obs, int step)>;

/// Summary of one rollout.
struct RolloutSummary {
  int steps = 0;
  double total_reward = 0;
  bool terminated = false;
  bool truncated = false;
};

/// Runs one episode from the environment's current state for at most `max_steps` steps (or until
/// it terminates or truncates) and writes the CSV trajectory to `out`.
/// Columns: step, every state component, action, action_name, the applied input, reward,
/// terminated, truncated. Row 0 is the start state; row t is the state after t steps with the
/// action, input and reward of the step that produced it.
RolloutSummary write_rollout_csv(Environment& env, const ActionSource& actions, int max_steps, std::ostream& out);

/// An action source that replays `actions` in order.
ActionSource scripted_actions(std::vector<int> actions);

}  // namespace cipg
