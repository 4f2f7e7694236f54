// `cipg render`: evaluation episodes drawn off-screen (render/) into a video or PNG frames.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/io.h"
#include "core/progress.h"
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

// Does `out` name a PNG sequence (a pattern with '%', a folder, or a name without extension)? The
// same classification as open_frame_sink (render/output.h).
bool png_output(const std::string& out) {
  std::error_code ec;
  const std::filesystem::path path(out);
  return out.find('%') != std::string::npos || (!out.empty() && out.back() == '/') ||
         std::filesystem::is_directory(path, ec) || !path.has_extension();
}

// A PNG pattern's folder ("dir" of "dir/step_%05d.png") is created when missing, as "-o dir/" is,
// if its parent exists; removed again if it is still empty when the render fails (no output).
class PatternFolder {
 public:
  explicit PatternFolder(const std::string& out) {
    if (out.find('%') == std::string::npos) return;
    const std::filesystem::path dir = std::filesystem::path(out).parent_path();
    std::error_code ec;
    if (dir.empty() || std::filesystem::exists(dir, ec)) return;
    const std::filesystem::path parent = dir.parent_path().empty() ? "." : dir.parent_path();
    require_input(std::filesystem::is_directory(parent, ec),
                  "output '" + out + "': the parent folder '" + parent.string() + "' of its folder does not exist");
    ensure_writable_directory(dir, "output folder");
    created_ = dir;
  }
  ~PatternFolder() {
    std::error_code ec;
    if (!kept_ && !created_.empty() && std::filesystem::is_empty(created_, ec)) std::filesystem::remove(created_, ec);
  }
  void keep() { kept_ = true; }

 private:
  std::filesystem::path created_;
  bool kept_ = false;
};

// "137 MB": a byte count for messages.
std::string bytes_text(std::uintmax_t bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1000 && u < 4) {
    v /= 1000;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof text, u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return text;
}

// Bytes written to `out` (a video file, or the PNG frames of the sequence); 0 if unknown.
std::uintmax_t output_bytes(const std::string& out, const FrameSink& sink) {
  std::error_code ec;
  if (!png_output(out)) {
    const auto size = std::filesystem::file_size(out, ec);
    return ec ? 0 : size;
  }
  FramePattern pattern;
  if (out.find('%') != std::string::npos) {
    pattern = parse_frame_pattern(out);
  } else {
    pattern.prefix = (std::filesystem::path(out) / "frame_").string();
  }
  std::uintmax_t total = 0;
  for (int i = 0; i < sink.frames(); ++i) {
    const auto size = std::filesystem::file_size(pattern.name(i), ec);
    if (!ec) total += size;
  }
  return total;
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

  // what will be written: at most one frame per state, episodes x (step limit + 1)
  const int step_limit = options.max_steps < 0 ? spec.max_episode_steps : options.max_steps;
  long long bound = static_cast<long long>(o.episodes) * (static_cast<long long>(step_limit) + 1);
  if (o.max_frames > 0) bound = std::min<long long>(bound, o.max_frames);
  const bool png = png_output(o.out);
  if (png && bound > kPngFramesLimit && o.max_frames < 0 && !o.yes)
    throw InputError("render: up to " + std::to_string(bound) + " PNG files (" + std::to_string(o.episodes) +
                     (o.episodes == 1 ? " episode" : " episodes") + " of up to " + std::to_string(step_limit) +
                     " steps, " + std::to_string(o.width) + "x" + std::to_string(o.height) + ") would go to '" + o.out +
                     "', more than " + std::to_string(kPngFramesLimit) +
                     "; pass --max-frames N to stop after N frames, --yes to write them all, or --max-steps");
  std::cerr << "render: up to " << bound << (png ? " PNG files" : " frames") << " (" << o.episodes
            << (o.episodes == 1 ? " episode" : " episodes") << " of up to " << step_limit << " steps, " << o.width
            << "x" << o.height << ") to " << o.out << '\n';

  // SIGINT/SIGTERM are polled before every frame (core/interrupt.h); installed before any file
  // exists, so a signal that arrives while the output is being opened is seen and cleaned up too
  install_interrupt_handlers();
  Renderer renderer(o.width, o.height);  // before any file exists: a context failure leaves nothing
  VideoOptions video;
  video.fps = o.fps;
  video.preset = o.preset;
  video.crf = o.crf;
  PatternFolder folder(o.out);
  std::unique_ptr<FrameSink> sink = open_frame_sink(o.out, o.width, o.height, video);

  bool capped = false;           // --max-frames reached: a complete output, not an interruption
  Progress progress("render", bound, "frames", progress_options(o.progress));
  const bool complete = render_episodes(*env, source, options, renderer, *sink, [&] {
    progress.update(sink->frames(), "");
    if (o.max_frames > 0 && sink->frames() >= o.max_frames) capped = true;
    return !capped && !interrupt_requested();
  });
  if ((!complete && !capped) || interrupt_requested()) {
    progress.finish("interrupted");
    sink.reset();  // discards the temporary video or the frames written so far
    std::cerr << "render: interrupted; no output written\n";
    return 130;
  }
  sink->finish();
  folder.keep();
  progress.set_total(sink->frames());  // episodes that ended early drew fewer frames than the bound
  progress.update(sink->frames(), "");  // the last frame (polled before it was drawn)
  progress.finish(capped ? "stopped at --max-frames" : "");
  std::cerr << "render: " << sink->frames() << (sink->frames() == 1 ? " frame (" : " frames (") << o.episodes
            << (o.episodes == 1 ? " episode" : " episodes") << ", " << o.width << "x" << o.height << ") to "
            << sink->description() << ", " << bytes_text(output_bytes(o.out, *sink))
            << (capped ? "; stopped at --max-frames " + std::to_string(o.max_frames) : "") << '\n';
  return 0;
}

}  // namespace cipg::cli
