#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/io.h"
#include "experiments/budget.h"
#include "experiments/runner.h"
#include "sweeps/sweep.h"
#include "sweeps/sweep_mpi.h"

namespace cipg::cli {

namespace {

int run_sweep_planned(const SweepCliOptions& o) {
  require_input(!o.spec.empty(), "sweep: give a sweep file (cipg sweep SPEC.toml), or use `cipg sweep merge OUT DIR...`");
  require_input(o.mpi == "auto" || o.mpi == "on" || o.mpi == "off",
                "sweep: --mpi '" + o.mpi + "' is invalid; expected auto, on or off");
  require_input(o.threads >= -1, "sweep: --threads " + std::to_string(o.threads) +
                                     " is invalid; expected a positive number of threads (0 = all cores)");
  SweepOptions options;
  options.runner.threads = o.threads;
  options.runner.progress = o.progress;
  options.resume = o.resume;
  options.figures = o.figures;
  if (!o.shard.empty()) options.shard = parse_shard(o.shard);

  // SIGINT/SIGTERM from here on: planning polls them per cell (parse_sweep throws Interrupted)
  install_interrupt_handlers();
  if (o.list_cells) {
    const SweepPlan plan = load_sweep(o.spec);
    StandardOutput stdout_file;
    stdout_file.stream() << sweep_cells_csv(plan);
    stdout_file.commit();
    return 0;
  }

  const bool launched = started_by_mpi_launcher();
  const bool use_mpi = o.mpi == "on" || (o.mpi == "auto" && launched);
  if (use_mpi && !sweep_mpi_built())
    throw InputError(std::string("sweep: ") +
                     (launched ? "started by an MPI launcher, but this cipg was built without MPI, so every rank "
                                 "would compute the whole sweep; "
                               : "--mpi on, but this cipg was built without MPI; ") +
                     "rebuild with libopenmpi-dev installed (CMake option CIPG_WITH_MPI), or use --shard i/N slices");
  SweepPlan plan = load_sweep(o.spec);
  {  // the budget before any work: every cell's runs (a shard or an MPI rank computes part of them)
    std::vector<const ExperimentSpec*> specs;
    for (const auto& cell : plan.cells) specs.push_back(&cell.spec);
    check_budget(estimate_work(specs), {resolve_threads(o.threads < 0 ? 0 : o.threads)}, o.force, "sweep");
  }
  const std::string stem = std::filesystem::path(o.spec).stem().string();
  const std::string out = o.out.empty() ? default_output_folder("sweep-" + stem) : o.out;

  SweepOutcome outcome;
  std::string where;
  if (use_mpi) {
    plan = SweepPlan();  // every rank plans again from the file (rank 0 broadcasts its text)
    const MpiSweepReport report = run_sweep_mpi(o.spec, out, options);
    if (report.rank != 0) return report.failed ? 2 : report.interrupted ? 130 : 0;
    outcome = report.outcome;
    auto count = [](int n, const char* what) { return std::to_string(n) + " " + what + (n == 1 ? "" : "s"); };
    where = " on " + count(report.ranks, "MPI rank") + " x " + count(report.threads, "thread") +
            " (runs computed per rank:";
    for (size_t n : report.runs_per_rank) where += " " + std::to_string(n);
    where += ")";
  } else {
    options.runner.threads = o.threads < 0 ? 0 : o.threads;
    outcome = run_sweep(plan, out, options);
  }
  for (const auto& w : outcome.warnings) std::cerr << "cipg: warning: " << w << '\n';
  if (!outcome.complete) {
    const std::string cause = interrupt_cause();
    if (cause.empty()) {  // not an interrupt: a defect of the scheduler; say so, never "interrupted"
      std::cerr << "cipg: internal error: the sweep ended with runs missing and no interrupt; finished runs are "
                   "kept in "
                << out << " (see STATUS); rerun with --resume\n";
      return 1;
    }
    std::cerr << "cipg: interrupted by " << cause << "; finished runs are kept in " << out << " (see STATUS); rerun with --resume\n";
    return 130;
  }
  std::cerr << "cipg: sweep of " << outcome.cells << " cells" << where << ": " << outcome.runs << " runs ("
            << outcome.computed << " computed, " << outcome.reused << " reused)";
  if (options.shard.enabled)
    std::cerr << " in shard " << options.shard.text() << "; combine the shards with `cipg sweep merge OUT DIR...`";
  std::cerr << "; results in " << out << '\n';
  return 0;
}

}  // namespace

int run_sweep(const SweepCliOptions& o) {
  try {
    return run_sweep_planned(o);
  } catch (const Interrupted&) {  // while the cells were resolved: nothing was written
    std::cerr << "cipg: interrupted while planning the sweep; nothing was written\n";
    return 130;
  }
}

int run_sweep_merge(const SweepMergeOptions& o) {
  const std::vector<std::filesystem::path> parts(o.parts.begin(), o.parts.end());
  const SweepOutcome outcome = merge_sweep_parts(o.out, parts, o.figures);
  for (const auto& w : outcome.warnings) std::cerr << "cipg: warning: " << w << '\n';
  std::cerr << "cipg: merged " << parts.size() << " folders: " << outcome.cells << " cells, " << outcome.reused
            << " runs; results in " << o.out << '\n';
  return 0;
}

}  // namespace cipg::cli
