#include "experiments/jobs.h"

#include <algorithm>
#include <iomanip>
#include <sstream>

#include "core/error.h"
#include "core/io.h"
#include "experiments/plot.h"
#include "experiments/results_io.h"
#include "experiments/stats.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

bool folder_is_empty(const fs::path& dir) {
  std::error_code ec;
  return !fs::exists(dir, ec) || (fs::is_directory(dir, ec) && fs::directory_iterator(dir, ec) == fs::directory_iterator());
}

std::string run_list(const std::vector<int>& runs) {
  std::string out;
  for (size_t i = 0; i < runs.size(); ++i) out += (i ? ", " : "") + std::to_string(runs[i]);
  return out;
}

}  // namespace

std::vector<std::string> write_experiment_figures(const ExperimentJob& job, const std::vector<RunResult>& runs) {
  std::vector<std::string> warnings;
  struct Metric {
    const char* name;
    const char* label;
    double IterationMetrics::*field;
  };
  std::vector<Metric> metrics;
  if (job.spec.env == "chain") {
    metrics = {{"mse_vstar", "MSE of V against V*", &IterationMetrics::mse_vstar},
               {"mse_vpi", "MSE of V against V of the current policy", &IterationMetrics::mse_vpi}};
  } else {
    metrics = {{"mean_steps", "mean steps per episode", &IterationMetrics::mean_steps},
               {"success_rate", "success rate", &IterationMetrics::success_rate}};
  }
  metrics.push_back({"theta_norm", "||theta||", &IterationMetrics::theta_norm});
  for (const Metric& m : metrics) {
    Series s;
    s.title = job.spec.algorithm;
    for (int it = 0; it <= job.spec.iterations; ++it) {
      std::vector<double> v;
      for (const auto& r : runs)
        if (!r.diverged && it < static_cast<int>(r.iterations.size())) v.push_back(r.iterations[it].*m.field);
      if (v.empty()) continue;
      const MeanInterval mi = mean_interval(v);
      s.x.push_back(it);
      s.y.push_back(mi.mean);
      s.lo.push_back(mi.low);
      s.hi.push_back(mi.high);
    }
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

JobsOutcome execute_jobs(const std::vector<ExperimentJob>& jobs, const RunnerOptions& options, bool resume,
                         bool figures) {
  JobsOutcome outcome;
  outcome.runs.resize(jobs.size());
  std::vector<std::vector<std::optional<RunResult>>> slots(jobs.size());
  std::vector<RunTask> tasks;
  std::vector<std::pair<size_t, int>> task_owner;  // (job, run)
  for (size_t j = 0; j < jobs.size(); ++j) {
    const ExperimentJob& job = jobs[j];
    const std::string config = experiment_config_toml(job.spec);
    const fs::path config_path = job.dir / "config.toml";
    std::error_code probe;
    if (fs::exists(job.dir, probe) && !fs::is_directory(job.dir, probe))
      throw InputError("output folder '" + job.dir.string() + "' exists and is not a folder");
    if (!resume && !folder_is_empty(job.dir))
      throw InputError("output folder '" + job.dir.string() +
                       "' already holds results; pass --resume to finish them, or choose another --out");
    ensure_writable_directory(job.dir, "output folder");
    std::error_code ec;
    if (resume && fs::exists(config_path, ec)) {
      if (read_file(config_path, "config") != config)
        throw InputError("cannot resume into '" + job.dir.string() +
                         "': its config.toml differs from this invocation's configuration");
    } else {
      write_file_atomic(config_path, config);
    }
    slots[j].resize(static_cast<size_t>(job.spec.runs));
    for (int r = 0; r < job.spec.runs; ++r) {
      if (resume) {
        if (auto rec = read_run_record(job.dir, job.spec, r)) {
          slots[j][static_cast<size_t>(r)] = std::move(*rec);
          ++outcome.reused;
          continue;
        }
      }
      tasks.push_back({&job.spec, r});
      task_owner.emplace_back(j, r);
    }
    write_file_atomic(job.dir / "STATUS", "running\n");
  }

  outcome.computed = run_tasks(tasks, options, [&](size_t i, RunResult&& r) {
    const auto [j, run] = task_owner[i];
    write_run_record(jobs[j].dir, jobs[j].spec, r);
    ensure_writable_directory(jobs[j].dir / "policies", "output folder");
    std::ostringstream name;
    name << "run_" << std::setw(3) << std::setfill('0') << run << ".json";
    write_policy_file(jobs[j].dir / "policies" / name.str(), jobs[j].spec, r);
    slots[j][static_cast<size_t>(run)] = std::move(r);
  });

  outcome.complete = true;
  for (size_t j = 0; j < jobs.size(); ++j) {
    std::vector<int> missing;
    for (size_t r = 0; r < slots[j].size(); ++r) {
      if (slots[j][r]) {
        outcome.runs[j].push_back(*slots[j][r]);
      } else {
        missing.push_back(static_cast<int>(r));
      }
    }
    if (missing.empty()) {
      write_result_tables(jobs[j].dir, jobs[j].spec, outcome.runs[j]);
      if (figures)
        for (auto& w : write_experiment_figures(jobs[j], outcome.runs[j])) outcome.warnings.push_back(w);
      write_file_atomic(jobs[j].dir / "STATUS", "complete\n");
    } else {
      outcome.complete = false;
      write_file_atomic(jobs[j].dir / "STATUS",
                        "incomplete: " + std::to_string(missing.size()) + " of " + std::to_string(jobs[j].spec.runs) +
                            " runs missing (" + run_list(missing) +
                            ")\nrun the same command with --resume to compute only these\n");
    }
  }
  std::sort(outcome.warnings.begin(), outcome.warnings.end());
  outcome.warnings.erase(std::unique(outcome.warnings.begin(), outcome.warnings.end()), outcome.warnings.end());
  return outcome;
}

}  // namespace cipg
