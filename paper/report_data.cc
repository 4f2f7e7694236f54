#include "paper/report_data.h"

#include <cmath>
#include <iterator>
#include <limits>
#include <sstream>

#include "envs/registry.h"

namespace cipg {
namespace report {

int task_iterations(const ReportContext& ctx, const std::string& env) {
  for (const auto& j : *ctx.jobs)
    if (j.variant.empty() && j.spec.env == env) return j.spec.iterations;
  return 0;
}

const ReportJob* find_job(const ReportContext& ctx, const std::string& variant, const std::string& env,
                          const std::string& backend, const std::string& algorithm) {
  for (const auto& j : *ctx.jobs)
    if (j.variant == variant && j.spec.env == env && j.spec.backend == backend && j.spec.algorithm == algorithm)
      return &j;
  return nullptr;
}

std::vector<double> metric_runs(const ReportJob* job, int iteration, double IterationMetrics::*field) {
  std::vector<double> v;
  if (!job) return v;
  for (const auto& r : job->runs)
    if (!r.diverged && iteration < static_cast<int>(r.iterations.size())) v.push_back(r.iterations[iteration].*field);
  return v;
}

MeanInterval metric_at(const ReportJob* job, int iteration, double IterationMetrics::*field) {
  return mean_interval(metric_runs(job, iteration, field));
}

std::vector<double> metric_runs_over(const ReportJob* job, int from, int to, double IterationMetrics::*field) {
  std::vector<double> v;
  if (!job) return v;
  for (const auto& r : job->runs) {
    if (r.diverged) continue;
    double sum = 0;
    int n = 0;
    for (int it = from; it <= to && it < static_cast<int>(r.iterations.size()); ++it) {
      sum += r.iterations[it].*field;
      ++n;
    }
    if (n > 0) v.push_back(sum / n);
  }
  return v;
}

std::vector<double> optimal_action_runs(const ReportJob* job, int iteration) {
  std::vector<double> v;
  if (!job) return v;
  for (const auto& r : job->runs) {
    if (r.diverged || iteration >= static_cast<int>(r.iterations.size())) continue;
    const auto& left = r.iterations[iteration].left_probability;
    const size_t n = left.size();
    if (n == 0) continue;
    double sum = 0;
    for (size_t s = 0; s < n; ++s) sum += 2 * s < n ? left[s] : 1.0 - left[s];
    v.push_back(sum / static_cast<double>(n));
  }
  return v;
}

double metric_mean_over(const ReportJob* job, int from, int to, double IterationMetrics::*field) {
  double sum = 0;
  int n = 0;
  for (int it = from; it <= to; ++it) {
    const double m = finite_mean(metric_runs(job, it, field));
    if (std::isfinite(m)) {
      sum += m;
      ++n;
    }
  }
  return n ? sum / n : kNaN;
}

std::vector<double> optimal_action_probability(const ReportJob* job, int iteration) {
  std::vector<double> out;
  if (!job) return out;
  std::vector<std::vector<double>> per_state;
  for (const auto& r : job->runs) {
    if (r.diverged || iteration >= static_cast<int>(r.iterations.size())) continue;
    const auto& left = r.iterations[iteration].left_probability;
    per_state.resize(left.size());
    const size_t n = left.size();
    for (size_t s = 0; s < n; ++s) per_state[s].push_back(2 * s < n ? left[s] : 1.0 - left[s]);
  }
  for (const auto& v : per_state) out.push_back(finite_mean(v));
  return out;
}

double episode_step_cap(const ReportJob* job) {
  for (const auto& [key, value] :
       job->spec.environment().resolve(evaluation_env_params(job->spec)))
    if (key == "max_episode_steps") return std::stod(value);
  return std::numeric_limits<double>::infinity();
}

double mean_train_seconds(const ReportJob* job) {
  if (!job || job->runs.empty()) return kNaN;
  double s = 0;
  for (const auto& r : job->runs) s += r.train_cpu_seconds;
  return s / static_cast<double>(job->runs.size());
}

Fig2Checkpoints fig2_checkpoints(const Fig2Params& params) {
  const int end = params.samples;
  return {std::max(params.record_every, end / 10), std::max(params.record_every, end / 5), end};
}

double fig2_norm_at(const Fig2Result& f2, const std::string& critic, int k) {
  const NormCurve& c = f2.curve(critic);
  for (size_t i = 0; i < f2.sample_counts.size(); ++i)
    if (f2.sample_counts[i] >= k) return c.theta_norm[i].mean;
  return c.theta_norm.back().mean;
}

std::span<const PaperTime> paper_table1() {
  static const PaperTime times[] = {{"chain", {kNaN, kNaN, 5.27, 3.68}},
                                    {"pendulum", {30.39, 40.34, 127.08, 47.89}},
                                    {"mountain_car", {4.29, 5.16, 10.67, 6.53}}};
  return times;
}

std::string fmt(double x, int digits) {
  if (!std::isfinite(x)) return "n/a";
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

std::string fmt_mi(const MeanInterval& m, int digits) {
  if (m.n == 0) return "n/a";
  if (m.n < 2) return fmt(m.mean, digits);
  return fmt(m.mean, digits) + " [" + fmt(m.low, digits) + ", " + fmt(m.high, digits) + "]";
}

std::string fmt_improvement(const std::string& a, const std::vector<double>& x, const std::string& b,
                            const std::vector<double>& y) {
  const MeanInterval p = improvement_interval(x, y);
  return "P(" + a + " > " + b + ") " + fmt_mi(p, 2);
}

std::string fmt_mean_iqm(const std::vector<double>& x, int digits) {
  return "mean " + fmt_mi(mean_interval(x), digits) + ", IQM " + fmt_mi(iqm_interval(x), digits);
}

}  // namespace report

std::vector<std::string> paper_algorithms() { return {std::begin(report::kAlgorithms), std::end(report::kAlgorithms)}; }

}  // namespace cipg
