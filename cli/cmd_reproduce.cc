#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/io.h"
#include "envs/registry.h"
#include "paper/reproduce.h"
#include "experiments/results_io.h"
#include "core/interrupt.h"
#include "core/progress.h"
#include "experiments/headline.h"
#include "render/episodes.h"

namespace cipg::cli {
namespace {
namespace fs = std::filesystem;

// One evaluation episode of run 0's final policy of selected experiments, as MP4 videos.
std::vector<std::pair<std::string, std::string>> render_final_policies(const fs::path& out, bool show_progress) {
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
  std::vector<const Clip*> present;  // the clips whose experiment ran (physics ones only with --backend physics)
  for (const Clip& c : clips) {
    std::error_code ec;
    if (fs::exists(policy_file_path(out / c.experiment, 0), ec)) present.push_back(&c);
  }
  Progress progress("reproduce: videos", static_cast<long long>(present.size()), "videos", progress_options(show_progress));
  for (size_t k = 0; k < present.size(); ++k) {
    const Clip& c = *present[k];
    const fs::path policy_path = policy_file_path(out / c.experiment, 0);
    const PolicyFile policy = read_policy_file(policy_path);
    auto env = make_training_environment(policy.spec);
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
                    *renderer, *sink, [&] {
                      const double within = std::min(1.0, sink->frames() / (c.max_steps + 1.0));
                      progress.update(static_cast<long long>(k),
                                      c.experiment + " frame " + std::to_string(sink->frames()),
                                      (static_cast<double>(k) + within) / static_cast<double>(present.size()));
                      return !interrupt_requested();
                    });
    if (interrupt_requested()) break;
    sink->finish();
    made.emplace_back(c.title, fs::relative(file, out).string());
    progress.update(static_cast<long long>(k + 1), c.experiment + " written");
  }
  progress.finish(interrupt_requested() ? "interrupted" : "");
  return made;
}

// The headline of every main experiment of the as-written reading (the folders directly under
// `out` holding a summary table), in name order, and where REPORT.md is.
void print_headlines(const fs::path& out) {
  std::vector<fs::path> dirs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out, ec))
    if (e.is_directory() && fs::exists(e.path() / "summary.csv", ec)) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  StandardOutput text;
  text.stream() << "Final iteration of each main experiment as written (mean [95% bootstrap interval] over the runs; "
                   "the other readings, the claims and their verdicts are in REPORT.md):\n";
  for (const auto& d : dirs) text.stream() << "  " << experiment_headline(d) << '\n';
  text.stream() << "REPORT.md: " << (out / "REPORT.md").string() << '\n';
  text.commit();
}

}  // namespace

int run_reproduce(const ReproduceCliOptions& o) {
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
  if (o.videos) r.make_videos = [progress = o.progress](const fs::path& out) { return render_final_policies(out, progress); };
  install_interrupt_handlers();
  const int code = reproduce(r);
  if (code == 0) print_headlines(r.out);
  return code;
}

}  // namespace cipg::cli
