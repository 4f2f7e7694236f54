// A random agent on every registered environment and backend: one episode each, uniformly random
// actions, printing the episode's length and return. Components: envs, envs_bullet, envs_box2d.
#include <cipg/envs/box2d/registry.h>
#include <cipg/envs/bullet/registry.h>
#include <cipg/envs/registry.h>

#include <cstdio>
#include <vector>

int main() {
  // The physics backends live in their own libraries: register them before looking anything up.
  cipg::register_bullet_environments();
  cipg::register_box2d_environments();

  cipg::Rng agent_rng(7);  // the agent's own stream; the environment has its own (reset's seed)
  for (const cipg::EnvironmentEntry& entry : cipg::environment_registry()) {
    auto env = cipg::make_environment(entry.id, entry.backend);
    const cipg::EnvSpec& spec = env->spec();
    std::vector<double> obs(static_cast<size_t>(spec.observation.dim()));
    env->reset(/*seed=*/1, obs);
    double episode_return = 0;
    int steps = 0;
    for (bool done = false; !done; ++steps) {
      const cipg::StepResult r = env->step(agent_rng.uniform_int(spec.num_actions()), obs);
      episode_return += r.reward;
      done = r.done();
    }
    std::printf("%-13s %-9s %4d steps, return %9.3f\n", entry.id.c_str(), entry.backend.c_str(), steps,
                episode_return);
  }
  return 0;
}
