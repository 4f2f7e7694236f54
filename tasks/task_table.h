#pragma once
// The built-in entries of the task table (internal: user code adds tasks with register_task).

#include <vector>

#include "tasks/task.h"

namespace cipg {

/// The tasks cipg ships: the paper's chain, pendulum and mountain car, then Gymnasium's
/// CartPole-v1, Acrobot-v1 and MountainCar-v0.
std::vector<Task> builtin_tasks();

/// Exact value errors on the chain walk (V* and V^pi by solving its Bellman equations).
ValueErrors chain_value_errors(const Environment& env, const FeatureMap& features, const Critic& critic,
                               const Policy& policy, double gamma);

}  // namespace cipg
