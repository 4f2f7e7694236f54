#include <fstream>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/io.h"
#include "core/rng.h"
#include "envs/env_text.h"
#include "envs/registry.h"
#include "experiments/results_io.h"
#include "experiments/rollout.h"

namespace cipg::cli {

int run_rollout(const RolloutOptions& o) {
  auto env = make_cli_environment(o.env, o.backend, o.params, o.noise);
  const EnvSpec& spec = env->spec();

  require_input(o.actions.empty() || o.policy.empty(), "rollout: give one of --actions or --policy, not both");
  int max_steps = o.max_steps < 0 ? spec.max_episode_steps : o.max_steps;
  ActionSource source;
  if (!o.policy.empty()) {
    source = policy_actions(read_policy_file(o.policy), spec, o.greedy, derive_seed(o.seed, 7));
  } else if (o.actions.empty()) {  // neither: uniformly random actions from their own seeded stream
    source = [rng = Rng(derive_seed(o.seed, 0xAC7)), n = spec.num_actions()](std::span<const double>, int) mutable {
      return rng.uniform_int(n);
    };
    std::cerr << "rollout: no --actions or --policy: uniformly random actions (seed " << o.seed << ")\n";
  } else {
    std::vector<int> actions = parse_actions(spec, o.actions);
    max_steps = std::min<int>(max_steps, static_cast<int>(actions.size()));
    source = scripted_actions(std::move(actions));
  }

  std::vector<double> obs(static_cast<size_t>(spec.observation.dim()));
  env->reset(o.seed, obs);
  if (!o.state.empty()) env->set_state(parse_state(spec, o.state));

  // streamed to its destination, so memory does not grow with the episode
  RolloutSummary summary;
  if (o.out == "-") {
    StandardOutput out;
    summary = write_rollout_csv(*env, source, max_steps, out.stream());
    out.commit();
  } else {
    AtomicFile out(o.out);
    summary = write_rollout_csv(*env, source, max_steps, out.stream());
    out.commit();
  }
  std::cerr << "rollout: " << summary.steps << " steps, return " << summary.total_reward
            << (summary.terminated ? ", terminated" : summary.truncated ? ", truncated" : "") << '\n';
  return 0;
}

}  // namespace cipg::cli
