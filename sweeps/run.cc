// Running sweeps: the cells' jobs, shards, the folder lock, preparing and finishing a sweep
// folder, local runs and merges of parts.
#include "sweeps/sweep.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <utility>

#include "core/error.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "experiments/config_file.h"
#include "experiments/run_records.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

std::optional<std::string> plan_difference(const SweepPlan& a, const SweepPlan& b) {
  if (a.cells.size() != b.cells.size())
    return std::to_string(a.cells.size()) + " cells instead of " + std::to_string(b.cells.size());
  for (size_t c = 0; c < a.cells.size(); ++c)
    if (a.cells[c].folder != b.cells[c].folder ||
        experiment_config_toml(a.cells[c].spec) != experiment_config_toml(b.cells[c].spec))
      return b.cells[c].folder + " differs";
  return std::nullopt;
}

std::optional<std::string> read_optional(const fs::path& p) {
  std::error_code ec;
  if (!fs::exists(p, ec)) return std::nullopt;
  return read_file(p, "file");
}

}  // namespace

bool SweepShard::owns(const SweepPlan& plan, size_t cell, int run) const {
  if (!enabled) return true;
  const size_t unit = plan.first_unit.at(cell) + static_cast<size_t>(run);
  return unit % static_cast<size_t>(count) == static_cast<size_t>(index);
}

std::string SweepShard::text() const { return std::to_string(index) + "/" + std::to_string(count); }

SweepShard parse_shard(const std::string& text, const std::string& option) {
  const size_t slash = text.find('/');
  SweepShard s;
  double i = -1, n = -1;
  if (slash == std::string::npos || !parse_double(text.substr(0, slash), i) || !parse_double(text.substr(slash + 1), n) ||
      i != std::floor(i) || n != std::floor(n) || n < 1 || n > 1e6 || i < 0 || i >= n)
    throw InputError(option + " '" + text + "' is invalid; expected i/N with integers 0 <= i < N (e.g. 0/4)");
  s.index = static_cast<int>(i);
  s.count = static_cast<int>(n);
  s.enabled = true;
  return s;
}


// ---------------------------------------------------------------------------------------------
std::vector<ExperimentJob> sweep_jobs(const SweepPlan& plan, const fs::path& out) {
  std::vector<ExperimentJob> jobs;
  jobs.reserve(plan.cells.size());
  for (const auto& cell : plan.cells) jobs.push_back({cell.spec, out / cell.folder});
  return jobs;
}

SweepFolderLock prepare_sweep_folder(const SweepPlan& plan, const fs::path& out, bool resume,
                                     const SweepShard& shard) {
  const bool empty = folder_is_empty(out, {".lock"});
  if (!resume && !empty)
    throw InputError("output folder '" + out.string() +
                     "' already holds results; pass --resume to finish them, or choose another --out");
  ensure_writable_directory(out, "output folder");
  SweepFolderLock lock(out);
  const fs::path sweep_file = out / "sweep.toml";
  const std::string shard_text = shard.enabled ? shard.text() + "\n" : "";
  std::error_code ec;
  if (resume && fs::exists(sweep_file, ec)) {
    const SweepPlan old = parse_sweep(read_file(sweep_file, "sweep file", kMaxInputFileBytes), sweep_file.string());
    if (auto diff = plan_difference(old, plan))
      throw InputError("cannot resume into '" + out.string() + "': its sweep.toml defines different cells (" + *diff +
                       "); resume with the same sweep file, or choose another --out");
    const std::string held = read_optional(out / "SHARD").value_or("");
    if (held != shard_text) {
      auto what = [](const std::string& s) {
        return s.empty() ? std::string("an unsharded sweep") : "shard " + s.substr(0, s.size() - 1);
      };
      throw InputError("cannot resume into '" + out.string() + "': it holds " + what(held) + ", not " +
                       what(shard_text));
    }
  } else if (resume && !empty) {
    throw InputError("cannot resume into '" + out.string() + "': it is not a sweep folder (no sweep.toml)");
  } else {
    write_file_atomic(sweep_file, plan.text);
    if (shard.enabled) write_file_atomic(out / "SHARD", shard_text);
  }
  write_sweep_cells(plan, out);
  write_status(out, "running\n");
  return lock;
}

namespace {

// The owned runs of a sweep without a record, and the cells they are in.
struct SweepMissing {
  size_t owned = 0, missing = 0, held = 0, cells_complete = 0;
  std::vector<std::string> cells;  // folders of the cells with missing owned runs
  /// "3 of 16 runs missing in 2 cells (cell_001, cell_004)"
  std::string text() const {
    std::vector<std::string> shown(cells.begin(), cells.begin() + std::min<size_t>(cells.size(), 10));
    return std::to_string(missing) + " of " + std::to_string(owned) + " runs missing in " +
           std::to_string(cells.size()) + " cells (" + join_names(shown, ", ") +
           (cells.size() > shown.size() ? ", ..." : "") + ")";
  }
};

SweepMissing sweep_missing(const SweepPlan& plan, const JobsProgress& progress) {
  SweepMissing m;
  for (size_t c = 0; c < plan.cells.size() && c < progress.done.size(); ++c) {
    bool all = true, missing_here = false;
    for (size_t r = 0; r < progress.done[c].size(); ++r) {
      if (progress.owned[c][r]) ++m.owned;
      if (progress.done[c][r]) {
        ++m.held;
      } else {
        all = false;
        if (progress.owned[c][r]) {
          ++m.missing;
          missing_here = true;
        }
      }
    }
    if (all) ++m.cells_complete;
    if (missing_here) m.cells.push_back(plan.cells[c].folder);
  }
  return m;
}

// After an error stopped the sweep (a full disk): every cell whose STATUS is not final and the
// sweep's own STATUS say "incomplete" with the error and what is missing. Never throws.
void mark_sweep_failed(const SweepPlan& plan, const fs::path& out, const std::vector<ExperimentJob>& jobs,
                       JobsProgress& progress, const std::string& failure) noexcept {
  mark_jobs_failed(jobs, progress, failure);
  std::string details;
  try {
    const SweepMissing m = sweep_missing(plan, progress);
    details = m.missing == 0 ? std::string("every run is finished, but writing the results stopped\n") : m.text() + "\n";
  } catch (...) {
  }
  mark_folder_failed(out, failure, details);
}

SweepOutcome finish_sweep_unguarded(const SweepPlan& plan, const fs::path& out, const std::vector<ExperimentJob>& jobs,
                                    JobsProgress& progress, const SweepOptions& options) {
  // each complete cell's statistics, accumulated while its tables are written (the runs are read
  // back one at a time and not kept)
  std::vector<std::optional<SweepCellAccumulator>> accumulators(plan.cells.size());
  std::vector<SweepCellStats> cells(plan.cells.size());
  size_t current = plan.cells.size();
  auto close_cell = [&] {
    if (current < accumulators.size() && accumulators[current]) {
      cells[current] = accumulators[current]->finish();
      accumulators[current].reset();
    }
  };
  JobsOutcome jobs_outcome = finish_jobs(jobs, progress, options.figures, /*keep_runs=*/false,
                                         [&](size_t job, const RunResult& run) {
                                           if (job != current) {
                                             close_cell();
                                             current = job;
                                             accumulators[job].emplace(plan.cells[job].spec);
                                           }
                                           accumulators[job]->add(run);
                                         });
  close_cell();
  SweepOutcome outcome;
  outcome.cells = plan.cells.size();
  outcome.computed = jobs_outcome.computed;
  outcome.reused = jobs_outcome.reused;
  outcome.warnings = jobs_outcome.warnings;
  outcome.complete = jobs_outcome.complete;
  const SweepMissing missing = sweep_missing(plan, progress);
  outcome.runs = missing.owned;
  outcome.cells_complete = missing.cells_complete;
  if (outcome.cells_complete == outcome.cells) {
    write_sweep_summary(plan, out, cells);
    if (options.figures)
      for (auto& w : write_sweep_figures(plan, out, cells)) outcome.warnings.push_back(w);
    write_status(out, "complete: " + std::to_string(plan.cells.size()) + " cells, " +
                                          std::to_string(plan.total_runs()) + " runs\n");
  } else if (outcome.complete) {
    write_status(out, "shard " + options.shard.text() + " complete: holds " +
                                          std::to_string(missing.held) + " of " + std::to_string(plan.total_runs()) +
                                          " runs\ncombine all shard folders with `cipg sweep merge OUT DIR...`\n");
  } else {
    write_status(out, "incomplete: " + missing.text() + "\nrun the same command with --resume to compute only these\n");
  }
  std::sort(outcome.warnings.begin(), outcome.warnings.end());
  outcome.warnings.erase(std::unique(outcome.warnings.begin(), outcome.warnings.end()), outcome.warnings.end());
  return outcome;
}

}  // namespace

SweepOutcome finish_sweep(const SweepPlan& plan, const fs::path& out, const std::vector<ExperimentJob>& jobs,
                          JobsProgress& progress, const SweepOptions& options) {
  try {
    return finish_sweep_unguarded(plan, out, jobs, progress, options);
  } catch (const std::exception& e) {
    mark_sweep_failed(plan, out, jobs, progress, e.what());
    throw;
  }
}

void fail_sweep(const SweepPlan& plan, const fs::path& out, const std::vector<ExperimentJob>& jobs,
                JobsProgress& progress, const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
  } catch (const std::exception& e) {
    mark_sweep_failed(plan, out, jobs, progress, e.what());
    throw;
  }
}

SweepOutcome run_sweep(const SweepPlan& plan, const fs::path& out, const SweepOptions& options) {
  const SweepFolderLock lock = prepare_sweep_folder(plan, out, options.resume, options.shard);
  const std::vector<ExperimentJob> jobs = sweep_jobs(plan, out);
  RunOwnership owned;
  if (options.shard.enabled)
    owned = [&](size_t cell, int run) { return options.shard.owns(plan, cell, run); };
  JobsProgress progress = prepare_jobs(jobs, options.resume, owned);
  RunnerOptions runner = options.runner;
  if (runner.label.empty()) runner.label = "sweep";
  std::vector<std::string> log_warnings;
  try {
    log_warnings = compute_missing_runs(jobs, progress, runner);
  } catch (...) {  // a full disk: the cells and the sweep say "incomplete" with the reason
    fail_sweep(plan, out, jobs, progress, std::current_exception());
  }
  SweepOutcome outcome = finish_sweep(plan, out, jobs, progress, options);
  outcome.warnings.insert(outcome.warnings.end(), log_warnings.begin(), log_warnings.end());
  return outcome;
}

SweepOutcome merge_sweep_parts(const fs::path& out, const std::vector<fs::path>& parts, bool figures) {
  require_input(!parts.empty(), "sweep merge: give the output folder and at least one sweep folder to merge");
  std::error_code ec;
  for (const auto& p : parts) {
    if (!fs::exists(p / "sweep.toml", ec))
      throw InputError("sweep merge: '" + p.string() + "' is not a sweep folder (it has no sweep.toml)");
    if (fs::exists(out, ec) && fs::equivalent(out, p, ec))
      throw InputError("sweep merge: the output folder '" + out.string() + "' is also an input; choose a new folder");
  }
  // a folder holding an earlier merge (one that failed, a full disk) is merged into again: the same
  // cells are checked by prepare_sweep_folder, records already there are kept; anything else is refused
  const bool again = fs::exists(out / "sweep.toml", ec) && !fs::exists(out / "SHARD", ec);
  if (!again && !folder_is_empty(out, {".lock"}))  // merge has no --resume: say so instead of prepare_sweep_folder's hint
    throw InputError("sweep merge: output folder '" + out.string() +
                     "' already holds results; merge into a new or empty folder");
  // the parts' sweep.toml are files cipg wrote: regular files only (no FIFO blocks the merge)
  const auto part_plan = [](const fs::path& file) {
    return parse_sweep(read_file(file, "sweep file", kMaxInputFileBytes), file.string());
  };
  const SweepPlan plan = part_plan(parts[0] / "sweep.toml");
  std::vector<std::optional<SweepShard>> shards;
  for (size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) {
      const SweepPlan other = part_plan(parts[i] / "sweep.toml");
      if (auto diff = plan_difference(plan, other))
        throw InputError("sweep merge: '" + parts[i].string() + "' holds a different sweep than '" +
                         parts[0].string() + "' (" + *diff + ")");
    }
    std::optional<SweepShard> shard;
    if (auto text = read_optional(parts[i] / "SHARD")) {
      std::string t = *text;
      while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
      shard = parse_shard(t, (parts[i] / "SHARD").string());
    }
    shards.push_back(shard);
  }
  std::vector<std::vector<std::optional<RunResult>>> found(plan.cells.size());
  std::vector<std::string> missing;
  std::set<std::string> missing_shards;
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    const SweepCell& cell = plan.cells[c];
    found[c].resize(static_cast<size_t>(cell.spec.runs));
    for (int r = 0; r < cell.spec.runs; ++r) {
      for (const auto& p : parts)
        if (auto rec = read_run_record(p / cell.folder, cell.spec, r)) {
          found[c][static_cast<size_t>(r)] = std::move(*rec);
          break;
        }
      if (found[c][static_cast<size_t>(r)]) continue;
      missing.push_back(cell.folder + " run " + std::to_string(r));
      for (size_t i = 0; i < shards.size(); ++i)
        if (shards[i] && shards[i]->owns(plan, c, r))
          missing_shards.insert(shards[i]->text() + " ('" + parts[i].string() + "')");
      if (!shards.empty() && shards[0]) {
        SweepShard owner = *shards[0];
        owner.index = static_cast<int>((plan.first_unit[c] + static_cast<size_t>(r)) % static_cast<size_t>(owner.count));
        bool given = false;
        for (const auto& s : shards) given = given || (s && s->count == owner.count && s->index == owner.index);
        if (!given) missing_shards.insert(owner.text() + " (not given)");
      }
    }
  }
  if (!missing.empty()) {
    std::vector<std::string> shown(missing.begin(), missing.begin() + std::min<size_t>(missing.size(), 8));
    throw InputError("sweep merge: " + std::to_string(missing.size()) + " of " + std::to_string(plan.total_runs()) +
                     " runs are in none of the given folders (" + join_names(shown, ", ") +
                     (missing.size() > shown.size() ? ", ..." : "") + ")" +
                     (missing_shards.empty()
                          ? std::string()
                          : "; they belong to shard " +
                                join_names(std::vector<std::string>(missing_shards.begin(), missing_shards.end()), ", ")) +
                     "; finish them with `cipg sweep SPEC --shard i/N --resume -o DIR`, then merge again");
  }
  const SweepShard unsharded;
  const SweepFolderLock lock = prepare_sweep_folder(plan, out, again, unsharded);
  const std::vector<ExperimentJob> jobs = sweep_jobs(plan, out);
  JobsProgress progress = prepare_jobs(jobs, again);
  for (size_t i = 0; i < progress.tasks.size(); ++i) {
    const size_t c = progress.task_job[i];
    const int r = progress.tasks[i].run;
    store_finished_run(jobs, c, std::move(*found[c][static_cast<size_t>(r)]), progress);
  }
  SweepOptions options;
  options.figures = figures;
  SweepOutcome outcome = finish_sweep(plan, out, jobs, progress, options);
  outcome.reused += outcome.computed;  // every run was computed elsewhere
  outcome.computed = 0;
  return outcome;
}

}  // namespace cipg
