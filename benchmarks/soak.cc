// Long-run soak of every environment and backend: millions of steps with random actions and
// random set-states; checks that every observation is finite and inside its spec box, that
// set_state/get_state round-trips exactly, and that resident memory stays flat.
// Usage: cipg_soak [--steps N] [--env ID] [--backend NAME]   (default 10,000,000 steps each)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "envs/registry.h"

namespace {

long resident_kib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  long long steps = 10000000;
  std::string only_env, only_backend;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--steps")) steps = std::atoll(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--env")) only_env = argv[i + 1];
    else if (!std::strcmp(argv[i], "--backend")) only_backend = argv[i + 1];
  }
  int failures = 0;
  std::printf("| environment | backend | steps | set-states | episodes | violations | RSS growth after 10%% (KiB) | steps/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (const auto& entry : cipg::environment_registry()) {
    if ((!only_env.empty() && entry.id != only_env) || (!only_backend.empty() && entry.backend != only_backend)) continue;
    auto env = entry.make({});
    const cipg::EnvSpec& spec = env->spec();
    std::vector<double> obs(spec.observation.dim()), state(spec.state.dim()), back(spec.state.dim());
    cipg::Rng rng(12345);
    env->reset(1, obs);
    long long sets = 0, episodes = 0, violations = 0;
    long rss_warm = -1;
    const auto t0 = std::chrono::steady_clock::now();
    for (long long t = 0; t < steps; ++t) {
      if (t == steps / 10) rss_warm = resident_kib();
      if (rng.uniform() < 0.02) {  // an i.i.d. training sample every ~50 steps
        env->sample_state(rng, state);
        env->set_state(state);
        env->get_state(back);
        if (back != state) ++violations;
        ++sets;
      }
      const cipg::StepResult r = env->step(rng.uniform_int(spec.num_actions()), obs);
      for (int i = 0; i < spec.observation.dim(); ++i)
        if (!std::isfinite(obs[i]) || obs[i] < spec.observation.low[i] || obs[i] > spec.observation.high[i])
          ++violations;
      if (!std::isfinite(r.reward)) ++violations;
      if (r.done()) {
        env->reset(obs);
        ++episodes;
      }
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const long growth = rss_warm < 0 ? 0 : resident_kib() - rss_warm;
    std::printf("| %s | %s | %lld | %lld | %lld | %lld | %ld | %.3g |\n", entry.id.c_str(), entry.backend.c_str(), steps,
                sets, episodes, violations, growth, static_cast<double>(steps) / seconds);
    std::fflush(stdout);
    if (violations > 0 || growth > 1024) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
