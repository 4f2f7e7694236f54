#include "experiments/jobs.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "experiments/config_file.h"
#include "experiments/live_metrics.h"
#include "experiments/metrics.h"
#include "experiments/plot.h"
#include "experiments/results_io.h"
#include "experiments/stats.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

std::string run_list(const std::vector<int>& runs) {
  std::string out;
  for (size_t i = 0; i < runs.size(); ++i) out += (i ? ", " : "") + std::to_string(runs[i]);
  return out;
}

std::string incomplete_status(const ExperimentJob& job, const std::vector<int>& missing, const std::string& failure) {
  if (missing.empty())  // every run finished; the tables, figures or STATUS could not be written
    return "incomplete: every run is finished, but writing the results stopped\nstopped by an error: " + failure +
           "\nrun the same command with --resume to write them\n";
  std::string text = "incomplete: " + std::to_string(missing.size()) + " of " + std::to_string(job.spec.runs) +
                     " runs missing (" + run_list(missing) + ")\n";
  if (!failure.empty()) text += "stopped by an error: " + failure + "\n";
  return text + "run the same command with --resume to compute only these\n";
}

// The record's promise kept: its policy file exists, parses, and holds this run's final policy
// under this configuration (the record is written after the policy, so a missing one means the
// policy was lost later: to a full disk, or by hand).
bool policy_matches_record(const ExperimentJob& job, const std::string& config, const RunResult& rec) {
  try {
    const fs::path path = policy_file_path(job.dir, rec.run);  // a regular file of the folder (no FIFO blocks)
    const PolicyFile p = parse_policy_text(read_file(path, "policy file", kMaxInputFileBytes), path.string());
    const int iterations = rec.iterations.empty() ? 0 : rec.iterations.back().iteration;
    return p.run == rec.run && p.iterations == iterations && experiment_config_toml(p.spec) == config &&
           p.policy == rec.final_policy;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::vector<std::string> write_experiment_figures(const ExperimentJob& job, const std::vector<RunResult>& runs) {
  std::vector<std::vector<IterationMetrics>> per_iteration(static_cast<size_t>(std::max(job.spec.iterations, 0)) + 1);
  for (const auto& r : runs)
    if (!r.diverged)
      for (size_t it = 0; it < per_iteration.size() && it < r.iterations.size(); ++it)
        per_iteration[it].push_back(r.iterations[it]);
  return write_experiment_figures(job, per_iteration);
}

std::vector<std::string> write_experiment_figures(const ExperimentJob& job,
                                                  const std::vector<std::vector<IterationMetrics>>& per_iteration) {
  std::vector<std::string> warnings;
  bool any_run = false;
  for (const auto& runs : per_iteration) any_run = any_run || !runs.empty();
  if (!any_run)  // every run diverged (a fault each): nothing to draw, said once
    return {"no figures in " + (job.dir / "figures").string() + ": every run diverged (runs.csv names each fault)"};
  for (const MetricInfo& m : task_metrics(job.spec.task(), false)) {
    Series s;
    s.title = job.spec.algorithm;
    for (int it = 0; it <= job.spec.iterations && it < static_cast<int>(per_iteration.size()); ++it) {
      std::vector<double> v;
      for (const IterationMetrics& metrics : per_iteration[static_cast<size_t>(it)]) v.push_back(metrics.*m.field);
      if (v.empty()) continue;
      const MeanInterval mi = mean_interval(v);
      s.x.push_back(it);
      s.y.push_back(mi.mean);
      s.lo.push_back(mi.low);
      s.hi.push_back(mi.high);
    }
    // A metric the algorithm does not measure (theta_norm without a critic: NaN in every run) gets no figure.
    if (std::none_of(s.y.begin(), s.y.end(), [](double y) { return std::isfinite(y); })) continue;
    Figure f;
    if (std::string(m.name) == "success_rate") f.y_range = std::make_pair(-0.02, 1.02);
    f.title = job.spec.name() + ": " + m.label;
    f.xlabel = "iteration";
    f.ylabel = m.label;
    f.series.push_back(s);
    std::string error;
    if (!write_figure(f, job.dir / "figures" / m.name, &error)) warnings.push_back(error);
  }
  return warnings;
}

JobsProgress prepare_jobs(const std::vector<ExperimentJob>& jobs, bool resume, const RunOwnership& owned) {
  JobsProgress progress;
  progress.done.resize(jobs.size());
  progress.owned.resize(jobs.size());
  for (size_t j = 0; j < jobs.size(); ++j) {
    const ExperimentJob& job = jobs[j];
    progress.done[j].assign(static_cast<size_t>(job.spec.runs), 0);
    progress.owned[j].assign(static_cast<size_t>(job.spec.runs), 1);
    bool owns_any = !owned;
    for (int r = 0; r < job.spec.runs && !owns_any; ++r) owns_any = owned(j, r);
    if (!owns_any) {  // nothing of this job here (a shard): no folder
      progress.owned[j].assign(static_cast<size_t>(job.spec.runs), 0);
      continue;
    }
    const std::string config = experiment_config_toml(job.spec);
    const fs::path config_path = job.dir / "config.toml";
    std::error_code probe;
    if (fs::exists(job.dir, probe) && !fs::is_directory(job.dir, probe))
      throw InputError("output folder '" + job.dir.string() + "' exists and is not a folder");
    if (!resume && !folder_is_empty(job.dir))
      throw InputError("output folder '" + job.dir.string() +
                       "' already holds results; pass --resume to finish them, or choose another --out");
    ensure_writable_directory(job.dir, "output folder");
    if (resume)  // temporaries of a killed process (kill -9 gives no chance to remove them)
      for (const fs::path& d : {job.dir, job.dir / "runs", job.dir / "policies", job.dir / "figures"})
        remove_stale_temporaries(d);
    std::error_code ec;
    if (resume && fs::exists(config_path, ec)) {
      if (read_file(config_path, "config") != config)
        throw InputError("cannot resume into '" + job.dir.string() +
                         "': its config.toml differs from this invocation's configuration");
    } else {
      write_file_atomic(config_path, config);
    }
    for (int r = 0; r < job.spec.runs; ++r) {
      if (owned && !owned(j, r)) {
        progress.owned[j][static_cast<size_t>(r)] = 0;
        continue;
      }
      if (resume) {
        auto rec = read_run_record(job.dir, job.spec, r, config);
        if (rec && policy_matches_record(job, config, *rec)) {
          progress.done[j][static_cast<size_t>(r)] = 1;
          ++progress.reused;
          continue;
        }
      }
      progress.tasks.push_back({&job.spec, r});
      progress.task_job.push_back(j);
    }
    write_status(job.dir, "running\n");
  }
  progress.finished.assign(jobs.size(), 0);
  return progress;
}

void store_finished_run(const std::vector<ExperimentJob>& jobs, size_t job, RunResult&& result,
                        JobsProgress& progress) {
  const ExperimentJob& target = jobs.at(job);
  const int run = result.run;
  if (run < 0 || run >= target.spec.runs) throw std::logic_error("store_finished_run: run index out of range");
  // the record last: it is what --resume trusts, so every artefact it promises exists before it
  ensure_writable_directory(target.dir / "policies", "output folder");
  write_policy_file(policy_file_path(target.dir, run), target.spec, result);
  write_run_record(target.dir, target.spec, result);
  progress.done[job][static_cast<size_t>(run)] = 1;
  ++progress.computed;
}

std::vector<std::string> compute_missing_runs(const std::vector<ExperimentJob>& jobs, JobsProgress& progress,
                                              const RunnerOptions& options) {
  std::vector<std::unique_ptr<LiveMetricsLog>> logs(jobs.size());
  for (size_t j = 0; j < jobs.size(); ++j) logs[j] = std::make_unique<LiveMetricsLog>(jobs[j].dir);
  RunnerOptions runner = options;
  runner.on_iteration = [&](size_t i, const IterationMetrics& m) {
    const size_t j = progress.task_job[i];
    logs[j]->append(jobs[j].spec, progress.tasks[i].run, m);
    if (options.on_iteration) options.on_iteration(i, m);
  };
  run_tasks(progress.tasks, runner,
            [&](size_t i, RunResult&& r) { store_finished_run(jobs, progress.task_job[i], std::move(r), progress); });
  std::vector<std::string> warnings;
  for (const auto& log : logs)
    if (!log->warning().empty()) warnings.push_back(log->warning());
  return warnings;
}

namespace {

// A finished run read back from its record (written by store_finished_run or found on resume);
// `config` is experiment_config_toml(job.spec).
RunResult read_finished_run(const ExperimentJob& job, int run, const std::string& config) {
  std::optional<RunResult> r = read_run_record(job.dir, job.spec, run, config);
  if (!r)
    throw InputError("run record '" + run_record_path(job.dir, run).string() +
                     "' disappeared while the results were written; run the same command with --resume");
  return std::move(*r);
}

}  // namespace

JobsOutcome finish_jobs(const std::vector<ExperimentJob>& jobs, JobsProgress& progress, bool figures, bool keep_runs,
                        const FinishedRunVisitor& visit) {
  JobsOutcome outcome;
  outcome.runs.resize(jobs.size());
  outcome.finished.assign(jobs.size(), 0);
  outcome.computed = progress.computed;
  outcome.reused = progress.reused;
  outcome.complete = true;
  for (size_t j = 0; j < jobs.size(); ++j) {
    std::vector<int> missing, elsewhere, held;
    for (size_t r = 0; r < progress.done[j].size(); ++r) {
      if (progress.done[j][r]) {
        held.push_back(static_cast<int>(r));
      } else if (progress.owned[j][r]) {
        missing.push_back(static_cast<int>(r));
      } else {
        elsewhere.push_back(static_cast<int>(r));
      }
    }
    outcome.finished[j] = held.size();
    if (held.empty() && missing.empty()) continue;  // no run of this job belongs here (a shard)
    const std::string config = experiment_config_toml(jobs[j].spec);
    if (missing.empty() && elsewhere.empty()) {
      try {
        // one run in memory at a time (unless kept): the tables stream, the figures use the
        // summary's per-iteration metrics
        ResultTables tables(jobs[j].dir, jobs[j].spec);
        for (int r : held) {
          RunResult run = read_finished_run(jobs[j], r, config);
          tables.add(run);
          if (visit) visit(j, run);
          outcome.diverged += run.diverged ? 1 : 0;
          if (keep_runs) outcome.runs[j].push_back(std::move(run));
        }
        tables.commit();
        if (figures)
          for (auto& w : write_experiment_figures(jobs[j], tables.iterations())) outcome.warnings.push_back(w);
        write_status(jobs[j].dir, "complete\n");
      } catch (const std::exception& e) {
        mark_jobs_failed(jobs, progress, e.what());
        throw;
      }
    } else {
      if (keep_runs)  // (the diverged count is of complete jobs only unless the runs are read anyway)
        for (int r : held) {
          outcome.runs[j].push_back(read_finished_run(jobs[j], r, config));
          outcome.diverged += outcome.runs[j].back().diverged ? 1 : 0;
        }
      if (missing.empty()) {
        write_status(jobs[j].dir, "partial: this folder holds runs " + run_list(held) + " of " +
                                      std::to_string(jobs[j].spec.runs) +
                                      " (one shard of a sweep; `cipg sweep merge` combines the shards)\n");
      } else {
        outcome.complete = false;
        write_status(jobs[j].dir, incomplete_status(jobs[j], missing, ""));
      }
    }
    if (j < progress.finished.size()) progress.finished[j] = 1;
  }
  std::sort(outcome.warnings.begin(), outcome.warnings.end());
  outcome.warnings.erase(std::unique(outcome.warnings.begin(), outcome.warnings.end()), outcome.warnings.end());
  return outcome;
}

void mark_jobs_failed(const std::vector<ExperimentJob>& jobs, JobsProgress& progress, const std::string& failure) noexcept {
  for (size_t j = 0; j < jobs.size() && j < progress.done.size(); ++j) {
    if (j < progress.finished.size() && progress.finished[j]) continue;
    std::vector<int> missing;
    bool here = false;
    for (size_t r = 0; r < progress.done[j].size(); ++r) {
      here = here || progress.owned[j][r];
      if (progress.owned[j][r] && !progress.done[j][r]) missing.push_back(static_cast<int>(r));
    }
    if (!here) continue;  // no folder of this job here (a shard)
    try {
      write_status(jobs[j].dir, incomplete_status(jobs[j], missing, failure));
    } catch (...) {  // best effort: the error itself is what the caller reports
    }
    if (j < progress.finished.size()) progress.finished[j] = 1;
  }
}

void mark_folder_failed(const fs::path& dir, const std::string& failure, const std::string& details) noexcept {
  try {
    write_status(dir, "incomplete: stopped by an error: " + failure + "\n" + details +
                          "run the same command with --resume to compute only what is missing\n");
  } catch (...) {  // best effort: the error itself is what the caller reports
  }
}

JobsOutcome execute_jobs(const std::vector<ExperimentJob>& jobs, const RunnerOptions& options, bool resume,
                         bool figures, bool keep_runs) {
  JobsProgress progress = prepare_jobs(jobs, resume);
  std::vector<std::string> log_warnings;
  try {
    log_warnings = compute_missing_runs(jobs, progress, options);
  } catch (const std::exception& e) {
    mark_jobs_failed(jobs, progress, e.what());
    throw;
  }
  JobsOutcome outcome = finish_jobs(jobs, progress, figures, keep_runs);
  outcome.warnings.insert(outcome.warnings.end(), log_warnings.begin(), log_warnings.end());
  return outcome;
}

}  // namespace cipg
