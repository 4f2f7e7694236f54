#include "experiments/metrics.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace cipg {

const std::vector<MetricInfo>& metric_catalogue() {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  static const std::vector<MetricInfo> metrics = {
      {"mse_vstar", "MSE of V against V*", &IterationMetrics::mse_vstar, 0, kInf},
      {"mse_vpi", "MSE of V against V of the current policy", &IterationMetrics::mse_vpi, 0, kInf},
      {"theta_norm", "||theta||", &IterationMetrics::theta_norm, 0, kInf},
      {"u_norm", "||u||", &IterationMetrics::u_norm, 0, kInf},
      {"mean_steps", "mean steps per episode", &IterationMetrics::mean_steps, 0, kInf},
      {"success_rate", "success rate", &IterationMetrics::success_rate, 0, 1},
      {"mean_return", "mean return per episode", &IterationMetrics::mean_return, -kInf, kInf},
  };
  return metrics;
}

const MetricInfo& metric_info(std::string_view name) {
  for (const auto& m : metric_catalogue())
    if (name == m.name) return m;
  throw std::invalid_argument("unknown metric '" + std::string(name) + "'");
}

bool reports_episodes(const Task& task) {
  return task.reports("mean_steps") || task.reports("success_rate") || task.reports("mean_return");
}

std::vector<MetricInfo> task_metrics(const Task& task, bool with_u_norm) {
  std::vector<MetricInfo> out;
  for (const auto& name : task.metrics) out.push_back(metric_info(name));
  out.push_back(metric_info("theta_norm"));
  if (with_u_norm) out.push_back(metric_info("u_norm"));
  return out;
}

}  // namespace cipg
