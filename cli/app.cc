// The command line of the suite (cipg::cli::main, cli/cli.h): the only file that includes CLI11;
// each subcommand fills a plain option struct and calls its run_* function.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cctype>
#include <iostream>

#include "cli/cli.h"
#include "cli/commands.h"
#include "cli/plugins.h"
#include "core/error.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "core/progress.h"
#include "core/version.h"
#include "envs/box2d/registry.h"
#include "envs/bullet/registry.h"
#include "envs/registry.h"
#include "algorithms/algorithm.h"

namespace {

// CLI11's help layout without its artefacts: a negated flag is listed as "--no-videos", not
// "--no-videos{false}"; an option's default shows as "=value" unless it is a "not given" marker
// (the description then says what happens without it).
class HelpFormatter : public CLI::Formatter {
 public:
  std::string make_option_name(const CLI::Option* opt, bool is_positional) const override {
    std::string name = CLI::Formatter::make_option_name(opt, is_positional);
    for (size_t open = name.find('{'); open != std::string::npos; open = name.find('{', open)) {
      const size_t close = name.find('}', open);
      name.erase(open, close == std::string::npos ? std::string::npos : close - open + 1);
    }
    return name;
  }
  std::string make_option_opts(const CLI::Option* opt) const override {
    std::string text;
    if (opt->get_type_size() != 0) {
      const std::string type = opt->get_type_name();  // "INT:INT in [0 - 4096]": the range is CLI11's check text
      if (!type.empty()) text += " " + type.substr(0, type.find(':'));
      std::string value = opt->get_default_str();
      if (type == "BOOLEAN" && (value == "1" || value == "0")) value = value == "1" ? "true" : "false";
      if (!value.empty() && value != "-1" && value != "[]" && value != "{}") text += "=" + value;
      if (opt->get_expected_max() == CLI::detail::expected_max_vector_size) text += " ...";
      if (opt->get_required()) text += " REQUIRED";
    }
    return text;
  }
};

/// Valid worker-thread counts: 0 means all cores.
const CLI::Range kThreads(0, 4096);

// A seed option: decimal digits only, 0 to `max` (CLI11 itself would wrap -1 to 2^64 - 1 and clamp
// values beyond the type to its largest).
CLI::Validator seed_check(const std::string& max) {
  return CLI::Validator(
      [max](std::string& value) -> std::string {
        const bool digits = !value.empty() && value.find_first_not_of("0123456789") == std::string::npos;
        const size_t first = std::min(value.find_first_not_of('0'), value.size() - 1);  // leading zeros
        const std::string significant = digits ? value.substr(first) : value;
        if (!digits || significant.size() > max.size() || (significant.size() == max.size() && significant > max))
          return "'" + value + "' is invalid; expected an integer in [0, " + max + "]";
        value = significant;  // "010" is ten, not CLI11's octal eight
        return "";
      },
      "");
}

// A --seed option: typed UINT64 in every subcommand, 0 to 2^64 - 1, decimal.
void add_seed(CLI::App& cmd, unsigned long long& seed, const std::string& description) {
  cmd.add_option("--seed", seed, description)->type_name("UINT64")->transform(seed_check("18446744073709551615"));
}

// -q,--quiet (and its older name --no-progress): no progress display on standard error.
void add_quiet(CLI::App& cmd, bool& progress) {
  cmd.add_flag("!-q,!--quiet", progress, "Print no progress on standard error (results and errors still are)");
  cmd.add_flag("!--no-progress", progress, "The same as --quiet");
}

// Every option that takes a value: an empty value is refused (it would silently mean "not given");
// an integer is decimal: 0x10, 0b1 and 0o7 are refused and leading zeros do not make octal.
void check_option_values(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size_max() == 0) continue;  // a flag
    const std::string type = opt->get_type_name();  // "INT", or "INT:" and the checks' descriptions
    if (type.rfind("INT", 0) == 0 || type.rfind("UINT", 0) == 0) {
      opt->transform(CLI::Validator(
          [](std::string& value) -> std::string {
            const size_t sign = !value.empty() && (value[0] == '-' || value[0] == '+') ? 1 : 0;
            if (value.size() > sign + 1 && value[sign] == '0') {
              if (std::isalpha(static_cast<unsigned char>(value[sign + 1])))
                return "'" + value + "' is not a decimal integer (hexadecimal, octal and binary forms are not accepted)";
              const size_t first = std::min(value.find_first_not_of('0', sign), value.size() - 1);
              value = value.substr(0, sign) + value.substr(first);
            }
            return "";
          },
          ""));
    }
    opt->transform(CLI::Validator(  // first of all checks (a transform goes in front)
        [](std::string& value) -> std::string {
          return value.empty() ? "an empty value is not accepted; give a value or leave the option out" : "";
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) check_option_values(*sub);
}

// ", bullet (pendulum, cartpole), box2d (mountain_car)": the non-analytic backends and their environments
std::string physics_backends_text() {
  std::vector<std::pair<std::string, std::vector<std::string>>> backends;
  for (const auto& e : cipg::environment_registry()) {
    if (e.backend == "analytic") continue;
    auto it = std::find_if(backends.begin(), backends.end(), [&](const auto& b) { return b.first == e.backend; });
    if (it == backends.end()) it = backends.insert(backends.end(), {e.backend, {}});
    it->second.push_back(e.id);
  }
  std::string out;
  for (const auto& [backend, ids] : backends) out += ", " + backend + " (" + cipg::join_names(ids) + ")";
  return out;
}

void add_envs(CLI::App& app, cipg::cli::EnvsOptions& o) {
  auto* cmd = app.add_subcommand("envs", "List environments, their backends and parameters with defaults");
  cmd->add_option("--env", o.env, "Only this environment");
  cmd->add_flag("--markdown", o.markdown, "Print Markdown tables");
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_envs(o)}; });
}

void add_algorithms(CLI::App& app, cipg::cli::AlgorithmsOptions& o) {
  auto* cmd = app.add_subcommand("algorithms", "List algorithms and their own parameters with defaults");
  cmd->add_option("--algorithm", o.algorithm, "Only this algorithm");
  cmd->add_flag("--markdown", o.markdown, "Print Markdown tables");
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_algorithms(o)}; });
}

void add_compare(CLI::App& app, cipg::cli::CompareCliOptions& o) {
  auto* cmd = app.add_subcommand(
      "compare", "Compare result folders of one task: learning curves, final table (mean, IQM), improvement, profile");
  cmd->add_option("dirs", o.dirs, "Result folders of cipg run (or experiment folders of reproduce or a sweep)")->required();
  cmd->add_option("-o,--out", o.out, "Output folder (default results/compare-<time>)");
  cmd->add_option("--metric", o.metric,
                  "Metric of the final table, improvement and profile (default: mean_return, else success_rate, ...)");
  cmd->add_flag("!--no-figures", o.figures, "Do not draw figures (gnuplot)");
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_compare(o)}; });
}

void add_rollout(CLI::App& app, cipg::cli::RolloutOptions& o) {
  auto* cmd = app.add_subcommand("rollout", "Run one episode and write its trajectory as CSV");
  cmd->add_option("--env", o.env, "Environment id (see `cipg envs`)")->required();
  cmd->add_option("--backend", o.backend, "Backend: analytic" + physics_backends_text());
  cmd->add_option("-p,--param", o.params, "Environment parameter key=value (repeatable)");
  cmd->add_option("--state", o.state, "Start state v1,v2,... (default: a seeded random start state)");
  cmd->add_option("--actions", o.actions,
                  "Action sequence: indices or names, 'a*k' repeats (e.g. 2*10,0*5); with neither --actions nor "
                  "--policy, actions are drawn uniformly at random (seeded by --seed)");
  cmd->add_option("--policy", o.policy, "Policy file written by `cipg run` or `cipg reproduce`");
  cmd->add_flag("--greedy", o.greedy, "Take the most probable action of the policy");
  add_seed(*cmd, o.seed, "Seed of the environment RNG (start state, noise, random actions), 0 to 2^64 - 1");
  cmd->add_option("--noise", o.noise, "Dynamics noise on or off (true/false)");
  cmd->add_option("--max-steps", o.max_steps, "Step limit (default: the environment's)")->check(CLI::Range(1, 100000000));
  cmd->add_option("-o,--out", o.out, "Output CSV file, '-' for standard output");
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_rollout(o)}; });
}

void add_run(CLI::App& app, cipg::cli::RunOptions& o) {
  auto* cmd = app.add_subcommand("run", "Run one experiment: an algorithm on an environment over independent runs");
  cmd->add_option("-c,--config", o.config, "TOML configuration file (see configs/)");
  cmd->add_option("--env", o.env, "Environment: " + cipg::join_names(cipg::environment_ids()));
  cmd->add_option("--backend", o.backend, "Backend: analytic (default)" + physics_backends_text());
  cmd->add_option("--algorithm", o.algorithm, "Algorithm: " + cipg::join_names(cipg::algorithm_names()));
  cmd->add_option("-p,--env-param", o.env_params, "Environment parameter key=value (repeatable)");
  cmd->add_option("-s,--set", o.params, "Experiment parameter key=value (repeatable; see --list-params)");
  cmd->add_option("--runs", o.runs, "Independent runs (default 20)")->check(CLI::Range(1, 1000000));
  cmd->add_option("--iterations", o.iterations, "Iterations per run (default: the paper's)")->check(CLI::Range(0, 1000000));
  cmd->add_option("--seed", o.seed, "Master seed, 0 to 2^64 - 1 (default 1, or the config file's)")->type_name("UINT64");
  cmd->add_option("-j,--threads", o.threads, "Worker threads (default: all cores)")->check(kThreads);
  cmd->add_option("-o,--out", o.out, "Output folder (default results/run-<experiment>-<time>)");
  cmd->add_flag("--resume", o.resume, "Finish the missing runs of an interrupted output folder");
  cmd->add_flag("--force", o.force, "Start even when the estimated time (24 h) or memory (half of RAM) bound is exceeded");
  cmd->add_flag("--list-params", o.list_params, "Print every experiment parameter with its resolved value and exit");
  add_quiet(*cmd, o.progress);
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_run(o)}; });
}

void add_figure(CLI::App& app, cipg::cli::FigureOptions& o) {
  auto* cmd = app.add_subcommand("figure", "Draw one of the paper's figures on its own (fig2: critic norms)");
  cmd->add_option("name", o.name, "Figure: fig2")->required();
  cmd->add_option("-p,--env-param", o.env_params, "Chain parameter key=value (repeatable)");
  cmd->add_option("-s,--set", o.params,
                  "Figure parameter key=value: samples, runs, seed, record_every, policy (uniform|optimal), gamma, "
                  "rlstd_xi, rc_xi, rrc_xi, frrc_xi, chain_sigma");
  cmd->add_option("-j,--threads", o.threads, "Worker threads (default: all cores)")->check(kThreads);
  cmd->add_option("-o,--out", o.out, "Output folder (default results/fig2-<time>)");
  add_quiet(*cmd, o.progress);
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_figure(o)}; });
}

void add_reproduce(CLI::App& app, cipg::cli::ReproduceCliOptions& o) {
  auto* cmd = app.add_subcommand("reproduce", "Reproduce the paper's experiments, figures and Table I with a REPORT.md");
  cmd->add_option("--profile", o.profile, "paper (default: the paper's protocol), quick, tiny");
  cmd->add_option("--backend", o.backend, "analytic (default) or physics (pendulum on Bullet, car on Box2D, beside analytic)");
  cmd->add_option("-o,--out", o.out, "Output folder (default results/reproduce-<profile>-<time>)");
  cmd->add_option("-j,--threads", o.threads, "Worker threads (default: all cores)")->check(kThreads);
  add_seed(*cmd, o.seed, "Master seed of every experiment and of Fig. 2, 0 to 2^64 - 1");
  cmd->add_flag("--resume", o.resume, "Finish an interrupted reproduction in --out, computing only missing runs");
  cmd->add_flag("--force", o.force, "Start even when the estimated time (24 h) or memory (half of RAM) bound is exceeded");
  cmd->add_flag("!--no-videos", o.videos, "Do not render videos of the final policies (OSMesa)");
  add_quiet(*cmd, o.progress);
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_reproduce(o)}; });
}

void add_sweep(CLI::App& app, cipg::cli::SweepCliOptions& o, cipg::cli::SweepMergeOptions& m) {
  auto* cmd = app.add_subcommand(
      "sweep", "Run an experiment over grid values and random samples of its parameters (locally, under mpirun, or in shards)");
  cmd->add_option("spec", o.spec, "Sweep file: a `cipg run` TOML configuration plus [sweep.grid] / [sweep.random]");
  cmd->add_option("-o,--out", o.out, "Output folder (default results/sweep-<file>-<time>)");
  cmd->add_flag("--resume", o.resume, "Finish an interrupted sweep in --out, computing only the missing runs");
  cmd->add_flag("--force", o.force, "Start even when the estimated time (24 h) or memory (half of RAM) bound is exceeded");
  cmd->add_option("-j,--threads", o.threads,
                  "Worker threads (default: all cores; under MPI, per rank: the node's cores divided by its ranks)");
  cmd->add_option("--shard", o.shard, "Compute only slice i/N (runs whose global index mod N == i) into --out");
  cmd->add_option("--mpi", o.mpi, "auto (default: MPI when started by mpirun/srun), on, off");
  cmd->add_flag("!--no-figures", o.figures, "Do not draw figures (gnuplot)");
  add_quiet(*cmd, o.progress);
  cmd->add_flag("--list-cells", o.list_cells, "Print the cells (folder, seed, values) and exit");
  auto* merge = cmd->add_subcommand("merge", "Combine shard folders of one sweep into the layout of an unsharded sweep");
  merge->add_option("out", m.out, "Output folder (empty, absent, or an earlier merge of the same sweep to redo)")
      ->required();
  merge->add_option("parts", m.parts, "Shard folders (written by cipg sweep --shard i/N)")->required();
  merge->add_flag("!--no-figures", m.figures, "Do not draw figures (gnuplot)");
  add_quiet(*merge, m.progress);
  merge->callback([&m] { throw cipg::cli::RunResult{cipg::cli::run_sweep_merge(m)}; });
  cmd->callback([&o, cmd] {
    if (cmd->get_subcommands().empty()) throw cipg::cli::RunResult{cipg::cli::run_sweep(o)};
  });
}

void add_render(CLI::App& app, cipg::cli::RenderOptions& o) {
  auto* cmd = app.add_subcommand("render", "Render evaluation episodes off-screen to a video (.mp4, .gif) or PNG frames");
  cmd->add_option("--env", o.env, "Environment id (see `cipg envs`)")->required();
  cmd->add_option("--backend", o.backend, "Backend: analytic" + physics_backends_text());
  cmd->add_option("-p,--param", o.params, "Environment parameter key=value (repeatable)");
  cmd->add_option("--state", o.state, "Start state of every episode v1,v2,... (default: seeded random starts)");
  cmd->add_option("--actions", o.actions, "Action sequence replayed in every episode (e.g. 2*10,0*5)");
  cmd->add_option("--policy", o.policy, "Policy file written by `cipg run` or `cipg reproduce` (policies/run_NNN.json)");
  cmd->add_flag("--greedy", o.greedy, "Take the most probable action of the policy");
  add_seed(*cmd, o.seed, "Seed of the environment RNG (start states, noise), 0 to 2^64 - 1");
  cmd->add_option("--noise", o.noise, "Dynamics noise on or off (true/false)");
  cmd->add_option("--episodes", o.episodes, "Number of episodes, drawn one after the other (1-1000)");
  cmd->add_option("--max-steps", o.max_steps, "Step limit per episode (default: the environment's)");
  cmd->add_option("--width", o.width, "Frame width in pixels (16-8192; even for .mp4)");
  cmd->add_option("--height", o.height, "Frame height in pixels (16-8192; even for .mp4)");
  cmd->add_option("--fps", o.fps, "Frames per second of the video (1-240; GIF 1-50)");
  cmd->add_option("--preset", o.preset, "x264 speed preset for .mp4: ultrafast (default), superfast, veryfast, ...");
  cmd->add_option("--crf", o.crf, "x264 constant rate factor for .mp4, 0-51 (default 20; lower is better)");
  cmd->add_option("--overlay", o.overlay, "Draw the environment, episode, step and return text (true/false)");
  cmd->add_option("-o,--out", o.out,
                  "Output: file.mp4, file.gif, a PNG pattern frames/step_%05d.png, or a folder (created if missing)")
      ->required();
  cmd->add_option("--max-frames", o.max_frames,
                  "Stop after this many frames (default: no limit; more than " + std::to_string(cipg::cli::kPngFramesLimit) +
                      " PNG frames need --max-frames or --yes)")
      ->check(CLI::Range(1, 100000000));
  cmd->add_flag("-y,--yes", o.yes, "Write more than " + std::to_string(cipg::cli::kPngFramesLimit) + " PNG frames without --max-frames");
  add_quiet(*cmd, o.progress);
  cmd->callback([&o] { throw cipg::cli::RunResult{cipg::cli::run_render(o)}; });
}

}  // namespace

int cipg::cli::main(int argc, char** argv) {
  cipg::register_bullet_environments();  // idempotent: a program may have registered them already
  cipg::register_box2d_environments();
  std::string command_line;  // as typed, plug-ins included (REPORT.md records it)
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  try {  // plug-ins register before the command line is built: its help lists what they add
    for (const std::string& path : take_plugin_options(argc, argv)) load_plugin(path);
  } catch (const cipg::InputError& e) {
    std::cerr << "cipg: error: " << e.what() << '\n';
    return 2;
  }
  cipg::use_checked_standard_output();  // write errors on stdout keep their reason (checked at the end)
  CLI::App app{"cipg: critic-iteration policy gradient benchmark suite (Li & Li, TNNLS)", "cipg"};
  app.formatter(std::make_shared<HelpFormatter>());
  app.option_defaults()->always_capture_default();  // every default in --help
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("cipg ") + cipg::version() + " (" + cipg::git_commit() + ")");
  // listed in --help in this order: the main job first
  std::string plugin_help;  // listed in --help only: the leading --plugin options were taken above
  app.add_option("--plugin", plugin_help,
                 "Load a plug-in (a shared library registering environments, tasks, algorithms, policy kinds) before "
                 "the subcommand; repeatable; also the colon-separated list CIPG_PLUGINS (docs/extending.md)");
  cipg::cli::ReproduceCliOptions reproduce;
  reproduce.command_line = command_line;
  add_reproduce(app, reproduce);
  cipg::cli::RunOptions run;
  add_run(app, run);
  cipg::cli::SweepCliOptions sweep;
  cipg::cli::SweepMergeOptions sweep_merge;
  add_sweep(app, sweep, sweep_merge);
  cipg::cli::CompareCliOptions compare;
  add_compare(app, compare);
  cipg::cli::FigureOptions figure;
  add_figure(app, figure);
  cipg::cli::RenderOptions render;
  add_render(app, render);
  cipg::cli::RolloutOptions rollout;
  add_rollout(app, rollout);
  cipg::cli::EnvsOptions envs;
  add_envs(app, envs);
  cipg::cli::AlgorithmsOptions algorithms;
  add_algorithms(app, algorithms);
  check_option_values(app);
  if (argc > 1 && argv[1][0] != '-') {
    std::string valid;
    bool known = false;
    for (const auto* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      valid += (valid.empty() ? "" : ", ") + sub->get_name();
      known = known || sub->get_name() == argv[1];
    }
    if (!known) {
      std::cerr << "cipg: error: unknown command '" << argv[1] << "'; valid commands: " << valid << '\n';
      return 2;
    }
  }
  const int code = [&] {
    try {
      cipg::progress_options(true);  // a bad CIPG_PROGRESS_SECONDS is refused before any work
      app.parse(argc, argv);
    } catch (const cipg::cli::RunResult& r) {
      return r.exit_code;
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      std::cerr << "cipg: error: " << e.what() << "\nRun with --help for usage.\n";
      return 2;
    } catch (const cipg::InputError& e) {
      std::cerr << "cipg: error: " << e.what() << '\n';
      cipg::finish_running_folders(e.what());  // no STATUS stays "running" (core/output_folder.h)
      return 2;
    } catch (const cipg::OutputError& e) {  // the machine's fault, not the input's: a full disk
      std::cerr << "cipg: error: " << e.what() << '\n';
      cipg::finish_running_folders(e.what());
      return 1;
    } catch (const std::exception& e) {
      std::cerr << "cipg: internal error: " << e.what() << '\n';
      cipg::finish_running_folders(e.what());
      return 1;
    }
    return 0;
  }();
  if (code != 0 && code != 130) cipg::finish_running_folders("the command ended with exit code " + std::to_string(code));
  try {  // whatever was printed reached standard output (`cipg envs > /dev/full` fails)
    cipg::check_standard_output();
  } catch (const cipg::OutputError& e) {
    std::cerr << "cipg: error: " << e.what() << '\n';
    return code != 0 ? code : 1;
  }
  return code;
}
