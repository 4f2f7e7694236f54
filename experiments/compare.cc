#include "experiments/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/io.h"
#include "experiments/config_file.h"
#include "experiments/plot.h"
#include "experiments/tables.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// "0.1234", "-31.5", "1.2e+05": four significant digits; "n/a" for NaN
std::string num(double x) {
  if (!std::isfinite(x)) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", x);
  return text;
}

std::string with_interval(const MeanInterval& m) {
  return m.n == 0 ? std::string("n/a") : num(m.mean) + " [" + num(m.low) + ", " + num(m.high) + "]";
}

// Refuses what is not a complete result folder.
void require_result_folder(const fs::path& dir) {
  std::error_code ec;
  require_input(fs::is_directory(dir, ec), "compare: '" + dir.string() + "' is not a folder");
  require_input(fs::exists(dir / "config.toml", ec) && fs::exists(dir / "raw.csv", ec),
                "compare: '" + dir.string() +
                    "' is not a result folder of cipg run (no config.toml and raw.csv); give experiment folders");
  const std::string status = fs::exists(dir / "STATUS", ec) ? read_file(dir / "STATUS", "status") : "";
  require_input(status == "complete\n", "compare: '" + dir.string() + "' is not complete (STATUS: " +
                                            (status.empty() ? "missing" : status.substr(0, status.find('\n'))) +
                                            "); finish it with the same command and --resume");
}

// The values of one folder's raw.csv: per metric and iteration, the finite values of its used runs.
ComparedFolder read_folder(const fs::path& dir, const std::vector<std::string>& metrics) {
  require_result_folder(dir);
  ComparedFolder f;
  f.dir = dir;
  f.spec = load_experiment_protocol(dir / "config.toml");
  std::istringstream raw(read_file(dir / "raw.csv", "raw table"));
  std::string line;
  std::getline(raw, line);
  const std::vector<std::string> header = split_csv_line(line);
  auto column = [&](const std::string& name) -> int {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int run_col = column("run"), it_col = column("iteration"), status_col = column("status");
  require_input(run_col >= 0 && it_col >= 0 && status_col >= 0,
                "compare: '" + (dir / "raw.csv").string() + "' lacks the columns run, iteration, status");
  std::vector<int> metric_col;
  for (const auto& m : metrics) metric_col.push_back(column(m));  // -1: an older folder without it
  f.values.assign(metrics.size(),
                  std::vector<std::vector<double>>(static_cast<size_t>(std::max(f.spec.iterations, 0)) + 1));
  int last_run = -1;
  bool run_diverged = false;
  while (std::getline(raw, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> row = split_csv_line(line);
    require_input(row.size() == header.size(), "compare: '" + (dir / "raw.csv").string() + "' has a malformed row");
    const int run = std::stoi(row[static_cast<size_t>(run_col)]);
    if (run != last_run) {
      last_run = run;
      ++f.runs;
      run_diverged = row[static_cast<size_t>(status_col)] == "diverged";
      f.diverged += run_diverged ? 1 : 0;
    }
    if (run_diverged) continue;  // left out of every statistic, as in summary.csv
    const int it = std::stoi(row[static_cast<size_t>(it_col)]);
    if (it < 0 || it > f.spec.iterations) continue;
    for (size_t m = 0; m < metrics.size(); ++m) {
      if (metric_col[m] < 0) continue;
      const std::string& cell = row[static_cast<size_t>(metric_col[m])];
      double v = kNaN;
      if (!cell.empty() && parse_double(cell, v)) f.values[m][static_cast<size_t>(it)].push_back(v);
    }
  }
  return f;
}

// The value of `field` as text in `spec`'s resolved parameters.
std::string parameter(const ExperimentSpec& spec, const std::string& name) {
  ExperimentSpec copy = spec;
  ParamList list;
  copy.bind(list);
  return list.get(name);
}

}  // namespace

bool higher_is_better(const std::string& metric, EnvSpec::Goal goal) {
  if (metric == "mean_return" || metric == "success_rate") return true;
  if (metric == "mean_steps") return goal != EnvSpec::Goal::kReach;  // survive: longer is better
  return false;                                                      // value errors, norms
}

std::string protocol_difference(const ExperimentSpec& a, const ExperimentSpec& b) {
  auto differ = [](const std::string& what, const std::string& x, const std::string& y) {
    return x == y ? std::string() : what + ": " + x + " in the first, " + y + " in the other";
  };
  std::string d = differ("task", a.env, b.env);
  if (d.empty()) d = differ("backend", a.backend, b.backend);
  if (d.empty()) {
    const auto ea = a.environment().resolve(evaluation_env_params(a));
    const auto eb = b.environment().resolve(evaluation_env_params(b));
    for (size_t i = 0; i < ea.size() && i < eb.size() && d.empty(); ++i)
      d = differ("env_params." + ea[i].first, ea[i].second, eb[i].second);
  }
  for (const char* name : {"samples_per_iteration", "iterations", "gamma", "eval_episodes", "eval_greedy", "eval_max_steps"})
    if (d.empty()) d = differ(name, parameter(a, name), parameter(b, name));
  return d;
}

Comparison compare_folders(const std::vector<fs::path>& dirs, const fs::path& out, const CompareOptions& options) {
  require_input(!dirs.empty(), "compare: give at least one result folder");
  // the protocol and task of the first folder, then every folder against it
  require_result_folder(dirs.front());
  const ExperimentSpec first = load_experiment_protocol(dirs.front() / "config.toml");
  const Task& task = first.task();
  const std::vector<std::string>& metrics = task.metrics;
  require_input(!metrics.empty(), "compare: task " + task.id + " reports no metrics");
  std::vector<ComparedFolder> folders;
  for (const fs::path& d : dirs) {
    folders.push_back(read_folder(d, metrics));
    const std::string diff = protocol_difference(first, folders.back().spec);
    require_input(diff.empty(), "compare: '" + d.string() + "' and '" + dirs.front().string() +
                                    "' were run under different protocols (" + diff +
                                    "); compare folders of one task, backend and protocol");
  }
  // labels: the algorithm, with the folder name where two folders share it
  std::map<std::string, int> uses;
  for (const auto& f : folders) ++uses[f.spec.algorithm];
  for (auto& f : folders)
    f.label = uses[f.spec.algorithm] > 1 ? f.spec.algorithm + " (" + f.dir.filename().string() + ")" : f.spec.algorithm;

  std::string metric = options.metric;
  if (metric.empty())
    for (const char* m : {"mean_return", "success_rate", "mean_steps", "mse_vpi", "mse_vstar"})
      if (metric.empty() && task.reports(m)) metric = m;
  if (metric.empty()) metric = metrics.front();
  const auto metric_at = std::find(metrics.begin(), metrics.end(), metric);
  require_input(metric_at != metrics.end(),
                "compare: task " + task.id + " does not report '" + metric + "'; it reports " + join_names(metrics));
  const size_t mi = static_cast<size_t>(metric_at - metrics.begin());
  const auto goal = make_training_environment(first)->spec().goal;
  const bool higher = higher_is_better(metric, goal);
  const int T = first.iterations;
  auto final_values = [&](const ComparedFolder& f, size_t m) { return f.values[m][static_cast<size_t>(T)]; };
  auto oriented = [&](std::vector<double> v) {  // larger is better after orientation
    if (!higher)
      for (double& x : v) x = -x;
    return v;
  };

  ensure_writable_directory(out, "output folder");
  Comparison c;
  std::ostringstream md, final_csv, improvement_csv, summary;
  md << "# Comparison: " << task.id << " (" << first.backend << ")\n\n";
  md << "Protocol: " << first.protocol.samples_per_iteration << " samples per iteration, " << T << " iterations, gamma "
     << num(first.protocol.gamma) << ", " << first.evaluation.episodes << " evaluation episodes per iteration ("
     << (first.evaluation.greedy ? "greedy" : "stochastic") << " policy"
     << (first.evaluation.max_steps > 0 ? ", at most " + std::to_string(first.evaluation.max_steps) + " steps" : "")
     << "). Intervals are 95% percentile bootstrap intervals over the runs (docs/statistics.md); diverged runs are "
        "left out and counted.\n\n| folder | algorithm | runs | diverged | seed |\n|---|---|---|---|---|\n";
  for (const auto& f : folders)
    md << "| `" << f.dir.string() << "` | " << f.label << " | " << f.runs << " | " << f.diverged << " | " << f.spec.seed
       << " |\n";

  // the final iteration: every metric's mean; the chosen one's IQM too
  md << "\n## Final iteration (" << T << ")\n\n`" << metric << "` (" << (higher ? "higher" : "lower")
     << " is better): mean and interquartile mean (IQM, the mean of the middle half of the runs)\n\n"
     << "| algorithm | runs | mean | IQM |\n|---|---|---|---|\n";
  final_csv << "folder,algorithm,metric,runs,mean,mean_lo,mean_hi,iqm,iqm_lo,iqm_hi\n";
  summary << task.id << " (" << first.backend << "), " << metric << " at iteration " << T << " (" << (higher ? "higher" : "lower")
          << " is better), mean [95% CI] and IQM [95% CI] over the runs:\n";
  size_t width = 9;
  for (const auto& f : folders) width = std::max(width, f.label.size());
  for (const auto& f : folders) {
    const std::vector<double> v = final_values(f, mi);
    const MeanInterval mean = mean_interval(v), iqm = iqm_interval(v);
    md << "| " << f.label << " | " << mean.n << " | " << with_interval(mean) << " | " << with_interval(iqm) << " |\n";
    summary << "  " << std::left << std::setw(static_cast<int>(width)) << f.label << "  " << std::setw(3) << mean.n
            << " runs  mean " << std::setw(28) << with_interval(mean) << "  IQM " << with_interval(iqm) << '\n';
  }
  for (size_t m = 0; m < metrics.size(); ++m)
    for (const auto& f : folders) {
      const std::vector<double> v = final_values(f, m);
      const MeanInterval mean = mean_interval(v), iqm = iqm_interval(v);
      final_csv << f.dir.string() << ',' << f.label << ',' << metrics[m] << ',' << mean.n << ',' << csv_number(mean.mean)
                << ',' << csv_number(mean.low) << ',' << csv_number(mean.high) << ',' << csv_number(iqm.mean) << ','
                << csv_number(iqm.low) << ',' << csv_number(iqm.high) << '\n';
    }
  if (metrics.size() > 1) {
    md << "\nEvery metric the task reports, mean [95% CI]:\n\n| algorithm";
    for (const auto& m : metrics) md << " | " << m;
    md << " |\n|---";
    for (size_t m = 0; m < metrics.size(); ++m) md << "|---";
    md << "|\n";
    for (const auto& f : folders) {
      md << "| " << f.label;
      for (size_t m = 0; m < metrics.size(); ++m) md << " | " << with_interval(mean_interval(final_values(f, m)));
      md << " |\n";
    }
  }

  // probability of improvement: P(row better than column) over runs drawn one from each
  md << "\n## Probability of improvement\n\nP(a run of the row is better than a run of the column) in `" << metric
     << "` at the final iteration, ties counted half, with its 95% stratified bootstrap interval:\n\n| better than";
  for (const auto& f : folders) md << " | " << f.label;
  md << " |\n|---";
  for (size_t j = 0; j < folders.size(); ++j) md << "|---";
  md << "|\n";
  improvement_csv << "metric,row,column,probability,lo,hi\n";
  for (const auto& a : folders) {
    md << "| " << a.label;
    for (const auto& b : folders) {
      if (&a == &b) {
        md << " | -";
        continue;
      }
      const MeanInterval p = improvement_interval(oriented(final_values(a, mi)), oriented(final_values(b, mi)));
      md << " | " << with_interval(p);
      improvement_csv << metric << ',' << a.label << ',' << b.label << ',' << csv_number(p.mean) << ',' << csv_number(p.low)
                      << ',' << csv_number(p.high) << '\n';
    }
    md << " |\n";
  }

  // learning curves and the performance profile
  md << "\n## Figures\n\n";
  if (options.figures) {
    for (size_t m = 0; m < metrics.size(); ++m) {
      Figure fig;
      fig.title = task.id + " (" + first.backend + "): " + metric_info(metrics[m]).label;
      fig.xlabel = "iteration";
      fig.ylabel = metric_info(metrics[m]).label;
      int runs = 0;
      for (const auto& f : folders) {
        Series s;
        s.title = f.label;
        for (int it = 0; it <= T; ++it) {
          const MeanInterval mean = mean_interval(f.values[m][static_cast<size_t>(it)]);
          if (mean.n == 0) continue;
          s.x.push_back(it), s.y.push_back(mean.mean), s.lo.push_back(mean.low), s.hi.push_back(mean.high);
          runs = std::max(runs, mean.n);
        }
        fig.series.push_back(std::move(s));
      }
      if (metrics[m] == "success_rate") fig.feasible = std::make_pair(0.0, 1.0);
      fig.caption = band_caption(runs);
      const std::string stem = "curves-" + metrics[m];
      std::string error;
      if (!write_figure(fig, out / "figures" / stem, &error)) c.warnings.push_back(error);
      md << "![" << metrics[m] << "](figures/" << stem << ".png)\n\n";
    }
    std::vector<double> pooled;
    for (const auto& f : folders)
      for (double x : final_values(f, mi)) pooled.push_back(x);
    if (!pooled.empty()) {
      const auto [lo, hi] = std::minmax_element(pooled.begin(), pooled.end());
      std::vector<double> taus;
      for (int k = 0; k <= 40; ++k) taus.push_back(*lo + (*hi - *lo) * k / 40.0);
      Figure fig;
      fig.title = task.id + ": performance profile of " + metric + " at iteration " + std::to_string(T);
      fig.xlabel = metric + " threshold tau";
      fig.ylabel = std::string("fraction of runs with ") + metric + (higher ? " > tau" : " < tau");
      fig.feasible = std::make_pair(0.0, 1.0);
      for (const auto& f : folders) {
        Series s;
        s.title = f.label;
        const auto profile =
            performance_profile(final_values(f, mi), taus, higher ? ProfileSide::kAbove : ProfileSide::kBelow);
        for (size_t k = 0; k < taus.size(); ++k)
          if (profile[k].n > 0)
            s.x.push_back(taus[k]), s.y.push_back(profile[k].mean), s.lo.push_back(profile[k].low),
                s.hi.push_back(profile[k].high);
        fig.series.push_back(std::move(s));
      }
      fig.caption = "shaded: pointwise 95% bootstrap CI of the fraction of runs";
      const std::string stem = "profile-" + metric;
      std::string error;
      if (!write_figure(fig, out / "figures" / stem, &error)) c.warnings.push_back(error);
      md << "![performance profile](figures/" << stem << ".png)\n\n";
    }
  } else {
    md << "(not drawn: --no-figures)\n\n";
  }
  md << "Tables: final.csv (every metric), improvement.csv.\n";
  c.markdown = md.str();
  c.summary = summary.str();
  write_file_atomic(out / "final.csv", final_csv.str());
  write_file_atomic(out / "improvement.csv", improvement_csv.str());
  write_file_atomic(out / "compare.md", c.markdown);
  return c;
}

}  // namespace cipg
