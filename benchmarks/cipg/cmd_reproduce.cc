#include <filesystem>
#include <iostream>

#include "benchmarks/cipg/commands.h"
#include "core/error.h"
#include "core/io.h"
#include "envs/registry.h"
#include "paper/reproduce.h"
#include "experiments/results_io.h"
#include "core/interrupt.h"
#include "render/episodes.h"

namespace cipg::cli {
namespace {
namespace fs = std::filesystem;

// One evaluation episode of run 0's final policy of selected experiments, as MP4 videos.
std::vector<std::pair<std::string, std::string>> render_final_policies(const fs::path& out) {
  struct Clip {
    std::string experiment;  // folder, relative to out
    std::string title;
    int max_steps;
    int fps;
  };
  const std::vector<Clip> clips = {
      {"chain-analytic-cipg-rrc", "chain walk, CIPG-RRC", 100, 10},
      {"pendulum-analytic-cipg-rrc", "inverted pendulum, CIPG-RRC", 600, 10},
      {"mountain_car-analytic-cipg-rrc", "mountain car, CIPG-RRC", 1500, 30},
      {"readings/iteration-clock-greedy/pendulum-analytic-cipg-rrc",
       "inverted pendulum, CIPG-RRC, reading iteration-clock-greedy (beta_clock = iteration, greedy)", 600, 10},
      {"pendulum-bullet-cipg-rrc", "inverted pendulum on Bullet, CIPG-RRC", 600, 10},
      {"mountain_car-box2d-cipg-rrc", "mountain car on Box2D, CIPG-RRC", 1500, 30},
  };
  std::vector<std::pair<std::string, std::string>> made;
  std::unique_ptr<Renderer> renderer;
  ensure_writable_directory(out / "videos", "output folder");
  for (const Clip& c : clips) {
    const fs::path policy_path = policy_file_path(out / c.experiment, 0);
    std::error_code ec;
    if (!fs::exists(policy_path, ec)) continue;
    const PolicyFile policy = read_policy_file(policy_path);
    auto env = make_environment(policy.spec.env, policy.spec.backend, policy.spec.env_params);
    const bool greedy = policy.spec.evaluation.greedy;
    EpisodeRenderOptions options;
    options.max_steps = c.max_steps;
    options.seed = derive_seed(policy.spec.seed, 0x71D);
    options.environment_label = policy.spec.env + " / " + policy.spec.backend;
    options.algorithm_label = policy.spec.algorithm + (greedy ? " (greedy)" : "") + ", run 0";
    options.iteration = policy.iterations;
    if (!renderer) renderer = std::make_unique<Renderer>(480, 360);
    VideoOptions video;
    video.fps = c.fps;
    std::string name = c.experiment;
    for (char& ch : name)
      if (ch == '/') ch = '_';
    const fs::path file = out / "videos" / (name + ".mp4");
    auto sink = open_frame_sink(file.string(), 480, 360, video);
    render_episodes(*env, policy_actions(policy, env->spec(), greedy, derive_seed(policy.spec.seed, 0x71E)), options,
                    *renderer, *sink, [] { return !interrupt_requested(); });
    if (interrupt_requested()) break;
    sink->finish();
    made.emplace_back(c.title, fs::relative(file, out).string());
  }
  return made;
}

}  // namespace

int run_reproduce(const ReproduceCliOptions& o) {
  require_input(o.seed >= 0, "reproduce: --seed must be a non-negative integer");
  require_input(o.threads >= 0, "reproduce: --threads must be 0 (all cores) or a positive integer");
  ReproduceOptions r;
  r.profile = o.profile;
  r.backend = o.backend;
  reproduce_profile(r.profile);  // validates the name before anything is written
  require_input(!(o.resume && o.out.empty()), "reproduce: --resume needs the --out folder of the interrupted run");
  r.out = o.out.empty() ? default_output_folder("reproduce-" + o.profile) : o.out;
  r.threads = o.threads;
  r.resume = o.resume;
  r.force = o.force;
  r.progress = o.progress;
  r.seed = static_cast<unsigned long long>(o.seed);
  r.command_line = o.command_line;
  if (o.videos) r.make_videos = render_final_policies;
  install_interrupt_handlers();
  return reproduce(r);
}

}  // namespace cipg::cli
