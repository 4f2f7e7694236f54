#include "render/episodes.h"

#include <algorithm>

namespace cipg {

bool render_episodes(Environment& env, const std::function<int(std::span<const double>, int)>& actions,
                     const EpisodeRenderOptions& o, Renderer& renderer, FrameSink& sink,
                     const std::function<bool()>& keep_going) {
  const EnvSpec& spec = env.spec();
  std::vector<double> obs(static_cast<size_t>(spec.observation.dim()));
  std::vector<uint8_t> rgb(static_cast<size_t>(renderer.width()) * static_cast<size_t>(renderer.height()) * 3);
  const int step_limit = o.max_steps < 0 ? spec.max_episode_steps : o.max_steps;
  Scene scene;
  Overlay overlay;
  // the return after each step of the current episode, for the overlay's plot; reserved for the
  // step limit (up to 65536 steps), so frames allocate nothing
  std::vector<double> returns;
  if (o.overlay) returns.reserve(static_cast<size_t>(std::clamp(step_limit, 0, 1 << 16)) + 1);
  if (o.overlay) {
    overlay.environment = o.environment_label;
    overlay.algorithm = o.algorithm_label;
    overlay.iteration = o.iteration;
  }
  auto frame = [&](int step, double ret, const char* status) {
    scene.clear();
    env.describe(scene);
    if (o.overlay) {
      overlay.step = step;
      overlay.episode_return = ret;
      overlay.status = status;
      returns.push_back(ret);
      overlay.returns = returns;
    }
    renderer.draw(scene, overlay, rgb);
    sink.write(rgb);
  };
  auto going = [&] { return !keep_going || keep_going(); };
  for (int episode = 0; episode < o.episodes; ++episode) {
    if (!going()) return false;
    if (episode == 0)
      env.reset(o.seed, obs);
    else
      env.reset(obs);
    if (!o.start_state.empty()) {
      env.set_state(o.start_state);
      env.observe(obs);
    }
    overlay.episode = o.overlay ? episode + 1 : -1;
    double ret = 0;
    returns.clear();
    frame(0, ret, "");
    for (int t = 0; t < step_limit; ++t) {
      if (!going()) return false;
      const StepResult r = env.step(actions(obs, t), obs);
      ret += r.reward;
      frame(t + 1, ret, r.terminated ? "terminated" : r.truncated ? "truncated" : "");
      if (r.done()) break;
    }
  }
  return true;
}

}  // namespace cipg
