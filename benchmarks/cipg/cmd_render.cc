// `cipg render`: evaluation episodes drawn off-screen (render/) into a video or PNG frames.
#include <iostream>

#include "benchmarks/cipg/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "envs/env_text.h"
#include "envs/registry.h"
#include "experiments/results_io.h"
#include "experiments/rollout.h"
#include "render/episodes.h"
#include "render/output.h"
#include "render/renderer.h"

namespace cipg::cli {
namespace {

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

  auto env = make_cli_environment(o.env, o.backend, o.params, o.noise);
  const EnvSpec& spec = env->spec();

  require_input(o.actions.empty() != o.policy.empty(), "render: give exactly one of --actions or --policy");
  EpisodeRenderOptions options;
  options.episodes = o.episodes;
  options.max_steps = o.max_steps;
  options.seed = o.seed;
  if (!o.state.empty()) options.start_state = parse_state(spec, o.state);
  options.overlay = o.overlay;
  options.environment_label = o.env + " / " + o.backend;
  ActionSource source;
  if (!o.policy.empty()) {
    const PolicyFile policy = read_policy_file(o.policy);
    source = policy_actions(policy, spec, o.greedy, derive_seed(o.seed, 7));
    options.algorithm_label = policy.spec.algorithm + (o.greedy ? " (greedy)" : "") + ", run " + std::to_string(policy.run);
    options.iteration = policy.iterations;
  } else {
    const std::vector<int> actions = parse_actions(spec, o.actions);
    options.max_steps = std::min(o.max_steps < 0 ? spec.max_episode_steps : o.max_steps, static_cast<int>(actions.size()));
    source = scripted_actions(actions);
    options.algorithm_label = "scripted actions";
  }

  Renderer renderer(o.width, o.height);  // before any file exists: a context failure leaves nothing
  VideoOptions video;
  video.fps = o.fps;
  video.preset = o.preset;
  video.crf = o.crf;
  std::unique_ptr<FrameSink> sink = open_frame_sink(o.out, o.width, o.height, video);

  install_interrupt_handlers();  // SIGINT/SIGTERM: polled before every frame (core/interrupt.h)
  const bool complete = render_episodes(*env, source, options, renderer, *sink, [] { return !interrupt_requested(); });
  if (!complete || interrupt_requested()) {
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
