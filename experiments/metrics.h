#pragma once
// The catalogue of per-iteration metrics: name, label, field of IterationMetrics and feasible
// range. A task lists which of them it reports (tasks/task.h); tables, figures and sweep
// summaries draw the ones it lists plus the weight norms.

#include <string_view>
#include <vector>

#include "experiments/experiment.h"
#include "tasks/task.h"

namespace cipg {

/// One metric of IterationMetrics.
struct MetricInfo {
  const char* name;                  ///< column name (raw.csv, summary.csv, cells.csv)
  const char* label;                 ///< axis label
  double IterationMetrics::*field;
  double low, high;                  ///< feasible range (may be infinite)
};

/// Every metric, in the order sweeps list them: mse_vstar, mse_vpi, theta_norm, u_norm, mean_steps,
/// success_rate, mean_return.
const std::vector<MetricInfo>& metric_catalogue();
/// The metric named `name`; throws std::invalid_argument for another name.
const MetricInfo& metric_info(std::string_view name);
/// What an experiment on `task` plots and summarises: the task's metrics, then theta_norm and, if
/// `with_u_norm`, u_norm.
std::vector<MetricInfo> task_metrics(const Task& task, bool with_u_norm);
/// True if `task` reports a metric of its evaluation episodes (mean_steps, success_rate,
/// mean_return): only then are episodes run.
bool reports_episodes(const Task& task);

}  // namespace cipg
