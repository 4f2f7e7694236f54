#include "experiments/rollout.h"

#include "core/params.h"

namespace cipg {

ActionSource scripted_actions(std::vector<int> actions) {
  return [actions = std::move(actions)](std::span<const double>, int step) {
    return actions.at(static_cast<size_t>(step));
  };
}

RolloutSummary write_rollout_csv(Environment& env, const ActionSource& actions, int max_steps, std::ostream& out) {
  const EnvSpec& spec = env.spec();
  std::vector<double> state(static_cast<size_t>(spec.state.dim())), obs(static_cast<size_t>(spec.observation.dim()));
  out << "step";
  for (const auto& name : spec.state.names) out << ',' << name;
  out << ",action,action_name," << spec.input_name << ",reward,terminated,truncated\n";
  auto write_state = [&] {
    env.get_state(state);
    for (double v : state) out << ',' << format_double(v);
  };
  out << 0;
  write_state();
  out << ",,,,,0,0\n";
  env.observe(obs);
  RolloutSummary summary;
  for (int t = 0; t < max_steps; ++t) {
    const int a = actions(obs, t);
    const StepResult r = env.step(a, obs);
    summary.steps = t + 1;
    summary.total_reward += r.reward;
    out << t + 1;
    write_state();
    out << ',' << a << ',' << spec.action_names[static_cast<size_t>(a)] << ',' << format_double(r.applied_input) << ','
        << format_double(r.reward) << ',' << (r.terminated ? 1 : 0) << ',' << (r.truncated ? 1 : 0) << '\n';
    if (r.done()) {
      summary.terminated = r.terminated;
      summary.truncated = r.truncated;
      break;
    }
  }
  return summary;
}

}  // namespace cipg
