// `cipg render`: evaluation episodes drawn off-screen (render/) into a video or PNG frames.
#include <csignal>
#include <iostream>

#include "benchmarks/cipg/commands.h"
#include "core/error.h"
#include "envs/env_text.h"
#include "envs/registry.h"
#include "experiments/rollout.h"
#include "render/output.h"
#include "render/renderer.h"

namespace cipg::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

// Catches SIGINT/SIGTERM for its lifetime so an interrupted render can discard its output cleanly.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupted = 0;
    struct sigaction action = {};
    action.sa_handler = on_interrupt;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};
};

void require_range(int value, int low, int high, const std::string& option, const std::string& note = "") {
  require_input(value >= low && value <= high, "render: " + option + " " + std::to_string(value) +
                                                   " is invalid; expected an integer in [" + std::to_string(low) +
                                                   ", " + std::to_string(high) + "]" + note);
}

}  // namespace

int run_render(const RenderOptions& o) {
  require_range(o.width, kMinFrameSide, kMaxFrameSide, "--width");
  require_range(o.height, kMinFrameSide, kMaxFrameSide, "--height");
  require_range(o.fps, 1, 240, "--fps");
  require_range(o.episodes, 1, 1000, "--episodes");
  require_input(o.max_steps >= -1,
                "render: --max-steps " + std::to_string(o.max_steps) + " is invalid; expected a step count >= 0");

  const EnvironmentEntry& entry = find_environment(o.env, o.backend);
  ParamMap params = parse_assignments(o.params, "--param");
  if (!o.noise)
    for (const auto& [k, v] : entry.noise_off) params[k] = v;
  auto env = entry.make(params);
  const EnvSpec& spec = env->spec();

  require_input(o.actions.empty() != o.policy.empty(), "render: give exactly one of --actions or --policy");
  require_input(o.policy.empty(), "render: --policy '" + o.policy +
                                      "' is not supported yet (policy files arrive with the actor-critic module); "
                                      "use --actions");
  const std::vector<int> actions = parse_actions(spec, o.actions);
  // The action source of every episode; a policy's ActionSource plugs in here.
  const ActionSource source = scripted_actions(actions);
  const int step_limit =
      std::min(o.max_steps < 0 ? spec.max_episode_steps : o.max_steps, static_cast<int>(actions.size()));
  std::vector<double> start;
  if (!o.state.empty()) start = parse_state(spec, o.state);

  Renderer renderer(o.width, o.height);  // before any file exists: a context failure leaves nothing
  VideoOptions video;
  video.fps = o.fps;
  video.preset = o.preset;
  video.crf = o.crf;
  std::unique_ptr<FrameSink> sink = open_frame_sink(o.out, o.width, o.height, video);

  std::vector<double> obs(static_cast<size_t>(spec.observation.dim()));
  std::vector<uint8_t> rgb(static_cast<size_t>(o.width) * static_cast<size_t>(o.height) * 3);
  Scene scene;
  Overlay overlay;
  if (o.overlay) {
    overlay.environment = o.env + " / " + o.backend;
    overlay.algorithm = "scripted actions";
  }
  auto frame = [&](int step, double ret, const char* status) {
    scene.clear();
    env->describe(scene);
    if (o.overlay) {
      overlay.step = step;
      overlay.episode_return = ret;
      overlay.status = status;
    }
    renderer.draw(scene, overlay, rgb);
    sink->write(rgb);
  };

  InterruptGuard guard;
  for (int episode = 0; episode < o.episodes && !g_interrupted; ++episode) {
    if (episode == 0)
      env->reset(o.seed, obs);
    else
      env->reset(obs);
    if (!start.empty()) {
      env->set_state(start);
      env->observe(obs);
    }
    overlay.episode = o.overlay ? episode + 1 : -1;
    double ret = 0;
    frame(0, ret, "");
    for (int t = 0; t < step_limit && !g_interrupted; ++t) {
      const StepResult r = env->step(source(obs, t), obs);
      ret += r.reward;
      frame(t + 1, ret, r.terminated ? "terminated" : r.truncated ? "truncated" : "");
      if (r.done()) break;
    }
  }
  if (g_interrupted) {
    sink.reset();  // discards the temporary video or the frames written so far
    std::cerr << "render: interrupted; no output written\n";
    return 130;
  }
  sink->finish();
  std::cerr << "render: " << sink->frames() << (sink->frames() == 1 ? " frame (" : " frames (") << o.episodes
            << (o.episodes == 1 ? " episode" : " episodes") << ", " << o.width << "x" << o.height << ") to "
            << sink->description() << '\n';
  return 0;
}

}  // namespace cipg::cli
