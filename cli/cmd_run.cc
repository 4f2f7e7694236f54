#include <ctime>
#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "envs/registry.h"
#include "tasks/task.h"
#include "experiments/budget.h"
#include "experiments/headline.h"
#include "experiments/jobs.h"
#include "experiments/results_io.h"

namespace cipg::cli {

std::string default_output_folder(const std::string& what) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
  return "results/" + what + "-" + stamp;
}

int run_run(const RunOptions& o) {
  ParamMap env_params = parse_assignments(o.env_params, "--env-param");
  ParamMap params = parse_assignments(o.params, "--set");
  if (o.runs >= 0) params["runs"] = std::to_string(o.runs);
  if (o.iterations >= 0) params["iterations"] = std::to_string(o.iterations);
  if (!o.seed.empty()) params["seed"] = o.seed;

  ExperimentSpec spec;
  if (!o.config.empty()) {
    require_input(o.env.empty() && o.backend.empty() && o.algorithm.empty(),
                  "run: --config sets env, backend and algorithm; do not also pass --env, --backend or --algorithm");
    spec = load_experiment_config(o.config, env_params, params);
  } else {
    require_input(!o.env.empty(), "run: give --config FILE or --env (" + join_names(environment_ids()) + ")");
    require_input(!o.algorithm.empty(), "run: give --algorithm (" + join_names(algorithm_names()) + ")");
    spec = make_experiment(o.env, o.backend.empty() ? "analytic" : o.backend, o.algorithm, env_params, params);
  }
  if (o.list_params) {
    ParamList list;
    spec.bind(list);
    for (const auto& p : list.specs())
      std::cout << p.name << " = " << list.get(p.name) << (p.unit.empty() ? "" : " " + p.unit) << "    " << p.doc
                << "; " << p.valid_values() << '\n';
    return 0;
  }
  const std::string out = o.out.empty() ? default_output_folder("run-" + spec.name()) : o.out;
  // Validate the folder before the first write (and again under its lock): empty, or with
  // --resume a run folder of the same configuration; never a reproduction, sweep or Fig. 2 folder.
  auto validate = [&] {
    require_folder_kind(out, FolderKind::kRun, "run");
    if (folder_kind(out) == FolderKind::kEmpty) return;
    if (!o.resume)
      throw InputError("output folder '" + out +
                       "' already holds results; pass --resume to finish them, or choose another --out");
    if (read_file(std::filesystem::path(out) / "config.toml", "config") != experiment_config_toml(spec))
      throw InputError("cannot resume into '" + out +
                       "': its config.toml differs from this invocation's configuration; nothing was written");
  };
  validate();
  check_budget(estimate_work({&spec}), {resolve_threads(o.threads)}, o.force, "run");
  ensure_writable_directory(out, "output folder");
  const FolderLock lock(out);  // refuses a second run or reproduce on this folder
  validate();
  RunnerOptions ro;
  ro.threads = o.threads;
  ro.progress = o.progress;
  ro.label = "run";  // the line's detail names the experiment
  install_interrupt_handlers();
  // resume = true: the folder was checked above to be empty (.lock aside) or this run's, and
  // resuming an empty folder is a fresh start (prepare_jobs would count .lock as results)
  // keep_runs false: the runs are not held (memory independent of --runs); the counts suffice here
  const JobsOutcome outcome = execute_jobs({{spec, out}}, ro, /*resume=*/true, /*figures=*/true, /*keep_runs=*/false);
  for (const auto& w : outcome.warnings) std::cerr << "cipg: warning: " << w << '\n';
  if (!outcome.complete) {
    std::cerr << "cipg: interrupted by " << interrupt_cause() << "; finished runs are kept in " << out << " (see STATUS); rerun with --resume\n";
    return 130;
  }
  const size_t diverged = outcome.diverged;
  std::cerr << "cipg: " << spec.runs << " runs (" << outcome.computed << " computed, " << outcome.reused
            << " reused), " << diverged << " diverged; results in " << out << '\n';
  StandardOutput headline;  // the results themselves go to standard output
  headline.stream() << experiment_headline(out) << "\n(mean [95% bootstrap interval] over the runs; per iteration: "
                    << (std::filesystem::path(out) / "summary.csv").string() << "; docs/results.md describes the files)\n";
  headline.commit();
  return 0;
}

}  // namespace cipg::cli
