// A sweep's tables and figures: cells.csv, summary.csv (per cell and metric) and the
// metric-against-axis figures.
#include "sweeps/sweep.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <utility>

#include "core/io.h"
#include "core/params.h"
#include "experiments/metrics.h"
#include "experiments/plot.h"
#include "experiments/stats.h"
#include "experiments/tables.h"
#include "tasks/task.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

constexpr size_t kMaxGroups = 8;  // series per sweep figure before falling back to one scatter
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<MetricInfo> sweep_metrics(const ExperimentSpec& spec) { return task_metrics(spec.task(), true); }

// One cell's statistics of one metric over its non-diverged runs.
using CellMetric = SweepCellStats::Metric;

std::string file_safe(const std::string& s) {
  std::string out;
  for (char ch : s) out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '_';
  return out;
}

}  // namespace

const SweepCellStats::Metric* SweepCellStats::find(const std::string& name) const {
  for (const auto& m : metrics)
    if (m.name == name) return &m;
  return nullptr;
}

SweepCellAccumulator::SweepCellAccumulator(const ExperimentSpec& spec) : spec_(spec) {
  for (const MetricInfo& m : sweep_metrics(spec)) metrics_.push_back({m.name, m.field, 0, 0, {}, {}});
}

void SweepCellAccumulator::add(const RunResult& r) {
  train_ += r.train_cpu_seconds;
  eval_ += r.eval_cpu_seconds;
  const size_t last = static_cast<size_t>(spec_.iterations);
  for (PerMetric& m : metrics_) {
    if (r.diverged) {
      ++m.excluded;
      continue;
    }
    ++m.used;
    m.finals.push_back(r.iterations.size() > last ? r.iterations[last].*m.field : kNaN);
    double sum = 0;
    int n = 0;
    for (const auto& it : r.iterations)
      if (std::isfinite(it.*m.field)) {
        sum += it.*m.field;
        ++n;
      }
    m.averages.push_back(n > 0 ? sum / n : kNaN);
  }
}

SweepCellStats SweepCellAccumulator::finish() const {
  SweepCellStats s;
  s.train_cpu_seconds = train_;
  s.eval_cpu_seconds = eval_;
  for (const PerMetric& m : metrics_)
    s.metrics.push_back({m.name, m.used, m.excluded, mean_interval(m.finals), mean_interval(m.averages)});
  return s;
}

std::string sweep_cells_csv(const SweepPlan& plan) {
  // every column once: a `seed` or `runs` axis is the cell's seed or runs column, not a second copy
  std::vector<size_t> axis_columns;
  for (size_t a = 0; a < plan.axes.size(); ++a)
    if (plan.axes[a].name != "seed" && plan.axes[a].name != "runs") axis_columns.push_back(a);
  std::ostringstream cells;
  cells << "cell,folder,seed";
  for (size_t a : axis_columns) cells << ',' << plan.axes[a].name;
  cells << ",runs\n";
  for (const auto& cell : plan.cells) {
    cells << cell.index << ',' << cell.folder << ',' << cell.spec.seed;
    for (size_t a : axis_columns) cells << ',' << cell.values[a];
    cells << ',' << cell.spec.runs << '\n';
  }
  return cells.str();
}

void write_sweep_cells(const SweepPlan& plan, const fs::path& out) { write_file_atomic(out / "cells.csv", sweep_cells_csv(plan)); }

void write_sweep_summary(const SweepPlan& plan, const fs::path& out, const std::vector<SweepCellStats>& cells) {
  std::ostringstream s;
  s << "cell,folder";
  for (const auto& axis : plan.axes) s << ',' << axis.name;
  s << ",seed,metric,runs_used,runs_excluded,final_iteration,final_mean,final_lo,final_hi,average_mean,average_lo,"
       "average_hi,train_cpu_s,eval_cpu_s\n";
  for (size_t c = 0; c < plan.cells.size(); ++c) {
    const SweepCell& cell = plan.cells[c];
    const double train = cells[c].train_cpu_seconds, eval = cells[c].eval_cpu_seconds;
    for (const CellMetric& m : cells[c].metrics) {
      s << cell.index << ',' << cell.folder;
      for (const auto& v : cell.values) s << ',' << v;
      s << ',' << cell.spec.seed << ',' << m.name << ',' << m.used << ',' << m.excluded << ','
        << cell.spec.iterations << ',' << csv_number(m.final_value.mean) << ',' << csv_number(m.final_value.low) << ','
        << csv_number(m.final_value.high) << ',' << csv_number(m.average.mean) << ',' << csv_number(m.average.low) << ','
        << csv_number(m.average.high) << ',' << format_double(train) << ',' << format_double(eval) << '\n';
    }
  }
  write_file_atomic(out / "summary.csv", s.str());
}

std::vector<std::string> write_sweep_figures(const SweepPlan& plan, const fs::path& out,
                                             const std::vector<SweepCellStats>& cells) {
  std::vector<std::string> warnings;
  std::vector<MetricInfo> metrics;  // union over the cells' tasks, in the catalogue's order
  for (const MetricInfo& m : metric_catalogue()) {
    bool used = false;
    for (const auto& cell : plan.cells)
      for (const MetricInfo& cm : sweep_metrics(cell.spec)) used = used || std::string(cm.name) == m.name;
    if (used) metrics.push_back(m);
  }
  bool same_iterations = true;
  for (const auto& cell : plan.cells) same_iterations = same_iterations && cell.spec.iterations == plan.cells[0].spec.iterations;
  for (const MetricInfo& metric : metrics) {
    std::vector<std::optional<CellMetric>> stats(plan.cells.size());
    for (size_t c = 0; c < plan.cells.size(); ++c) {
      bool applies = false;
      for (const MetricInfo& cm : sweep_metrics(plan.cells[c].spec)) applies = applies || std::string(cm.name) == metric.name;
      if (applies && cells[c].find(metric.name)) stats[c] = *cells[c].find(metric.name);
    }
    for (size_t a = 0; a < plan.axes.size(); ++a) {
      const SweepAxis& axis = plan.axes[a];
      bool other_random = false;
      for (size_t b = 0; b < plan.axes.size(); ++b)
        other_random = other_random || (b != a && plan.axes[b].kind != SweepAxis::Kind::kGrid);
      std::vector<std::string> group_names;
      std::vector<std::vector<size_t>> groups;
      for (size_t c = 0; c < plan.cells.size(); ++c) {
        if (!stats[c]) continue;
        std::vector<std::string> parts;
        for (size_t b = 0; b < plan.axes.size(); ++b)
          if (b != a) parts.push_back(plan.axes[b].name + "=" + plan.cells[c].values[b]);
        const std::string key = join_names(parts, ", ");
        auto it = std::find(group_names.begin(), group_names.end(), key);
        if (it == group_names.end()) {
          group_names.push_back(key);
          groups.emplace_back();
          it = group_names.end() - 1;
        }
        groups[static_cast<size_t>(it - group_names.begin())].push_back(c);
      }
      const bool scatter = other_random || groups.size() > kMaxGroups;
      if (scatter) {
        std::vector<size_t> all;
        for (const auto& g : groups) all.insert(all.end(), g.begin(), g.end());
        groups = {all};
        group_names = {"all cells"};
      }
      auto x_of = [&](size_t c) {
        const std::string& v = plan.cells[c].values[a];
        double x = 0;
        if (axis.numeric() && parse_double(v, x)) return x;
        if (axis.kind == SweepAxis::Kind::kGrid) {
          const auto it = std::find(axis.values.begin(), axis.values.end(), v);
          if (it != axis.values.end()) return static_cast<double>(it - axis.values.begin());
        }
        return kNaN;
      };
      Figure f;
      f.title = std::string(metric.label) + (same_iterations ? " after iteration " + std::to_string(plan.cells[0].spec.iterations)
                                                            : " at the final iteration") +
                " vs " + axis.name;
      f.xlabel = axis.name;
      f.ylabel = std::string(metric.label) + " (mean over runs, 95% interval)";
      if (std::string(metric.name) == "success_rate") f.y_range = std::make_pair(-0.02, 1.02);
      if (!axis.numeric() && axis.kind == SweepAxis::Kind::kGrid)
        for (size_t i = 0; i < axis.values.size(); ++i) f.x_tics.emplace_back(static_cast<double>(i), axis.values[i]);
      double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x;
      for (size_t g = 0; g < groups.size(); ++g) {
        Series s;
        s.title = group_names[g].empty() ? std::string(metric.name) : group_names[g];
        s.style = (axis.kind != SweepAxis::Kind::kGrid || scatter) ? Series::Style::kPoints : Series::Style::kErrorBars;
        std::vector<std::pair<double, size_t>> order;
        for (size_t c : groups[g]) order.emplace_back(x_of(c), c);
        std::stable_sort(order.begin(), order.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
        for (const auto& [x, c] : order) {
          const MeanInterval& mi = stats[c]->final_value;
          if (!std::isfinite(x) || !std::isfinite(mi.mean)) continue;
          s.x.push_back(x);
          s.y.push_back(mi.mean);
          s.lo.push_back(mi.low);
          s.hi.push_back(mi.high);
          lo_x = std::min(lo_x, x);
          hi_x = std::max(hi_x, x);
        }
        if (!s.x.empty()) f.series.push_back(std::move(s));
      }
      if (f.series.empty()) continue;
      f.log_x = axis.numeric() && lo_x > 0 &&
                (axis.kind == SweepAxis::Kind::kLogUniform || (axis.kind == SweepAxis::Kind::kGrid && hi_x >= 10 * lo_x));
      std::string error;
      if (!write_figure(f, out / "figures" / (std::string(metric.name) + "-vs-" + file_safe(axis.name)), &error))
        warnings.push_back(error);
    }
  }
  return warnings;
}

}  // namespace cipg
