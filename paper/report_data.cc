#include "paper/report_data.h"

#include <algorithm>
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

namespace {

const ReportJob* lookup(const ReportContext& ctx, const std::string& variant, const std::string& env,
                        const std::string& backend, const std::string& algorithm) {
  for (const auto& j : *ctx.jobs)
    if (j.variant == variant && j.spec.env == env && j.spec.backend == backend && j.spec.algorithm == algorithm)
      return &j;
  return nullptr;
}

bool readable(const RunResult& r, int iteration) {
  return !r.diverged && iteration >= 0 && iteration < static_cast<int>(r.iterations.size());
}

}  // namespace

JobRuns find_job(const ReportContext& ctx, const std::string& variant, const std::string& env,
                 const std::string& backend, const std::string& algorithm) {
  const ReportJob* j = lookup(ctx, variant, env, backend, algorithm);
  if (!j) {
    const auto alias = ctx.fallback.find(variant);
    if (alias != ctx.fallback.end()) j = lookup(ctx, alias->second, env, backend, algorithm);
  }
  if (!j) return {};
  if (ctx.resample) {
    const auto order = ctx.resample->find(j->runs.size());
    if (order != ctx.resample->end()) return {j, &order->second};
  }
  return {j};
}

std::vector<double> metric_runs(JobRuns job, int iteration, double IterationMetrics::*field) {
  std::vector<double> v;
  for (size_t k = 0; k < job.size(); ++k) {
    const RunResult& r = job[k];
    v.push_back(readable(r, iteration) ? r.iterations[static_cast<size_t>(iteration)].*field : kNaN);
  }
  return v;
}

MeanInterval metric_at(JobRuns job, int iteration, double IterationMetrics::*field) {
  return mean_interval(metric_runs(job, iteration, field));
}

std::vector<double> metric_runs_over(JobRuns job, int from, int to, double IterationMetrics::*field) {
  std::vector<double> v;
  for (size_t k = 0; k < job.size(); ++k) {
    const RunResult& r = job[k];
    double sum = 0;
    int n = 0;
    for (int it = from; it <= to && readable(r, it); ++it) {
      sum += r.iterations[static_cast<size_t>(it)].*field;
      ++n;
    }
    v.push_back(n > 0 ? sum / n : kNaN);
  }
  return v;
}

namespace {

// P(optimal action | s) of state index s of n: left in the left half, right in the right half
double optimal_probability(const std::vector<double>& left, size_t s) {
  return 2 * s < left.size() ? left[s] : 1.0 - left[s];
}

}  // namespace

std::vector<double> optimal_action_runs(JobRuns job, int iteration) {
  std::vector<double> v;
  for (size_t k = 0; k < job.size(); ++k) {
    const RunResult& r = job[k];
    const std::vector<double>* left =
        readable(r, iteration) ? &r.iterations[static_cast<size_t>(iteration)].left_probability : nullptr;
    if (!left || left->empty()) {
      v.push_back(kNaN);
      continue;
    }
    double sum = 0;
    for (size_t s = 0; s < left->size(); ++s) sum += optimal_probability(*left, s);
    v.push_back(sum / static_cast<double>(left->size()));
  }
  return v;
}

std::vector<std::vector<double>> optimal_action_by_state(JobRuns job, int iteration) {
  std::vector<std::vector<double>> per_state;
  for (size_t k = 0; k < job.size(); ++k) {
    const RunResult& r = job[k];
    if (!readable(r, iteration)) continue;
    const auto& left = r.iterations[static_cast<size_t>(iteration)].left_probability;
    if (per_state.empty()) per_state.assign(left.size(), std::vector<double>(job.size(), kNaN));
    for (size_t s = 0; s < left.size() && s < per_state.size(); ++s) per_state[s][k] = optimal_probability(left, s);
  }
  return per_state;
}

double metric_mean_over(JobRuns job, int from, int to, double IterationMetrics::*field) {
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

std::vector<double> optimal_action_probability(JobRuns job, int iteration) {
  std::vector<double> out;
  for (const auto& runs : optimal_action_by_state(job, iteration)) out.push_back(finite_mean(runs));
  return out;
}

double episode_step_cap(JobRuns job) {
  for (const auto& [key, value] :
       job->spec.environment().resolve(evaluation_env_params(job->spec)))
    if (key == "max_episode_steps") return std::stod(value);
  return std::numeric_limits<double>::infinity();
}

std::vector<double> train_seconds_runs(JobRuns job) {
  std::vector<double> v;
  for (size_t k = 0; k < job.size(); ++k) v.push_back(job[k].train_cpu_seconds);
  return v;
}

double mean_train_seconds(JobRuns job) {
  if (job.size() == 0) return kNaN;
  double s = 0;
  for (size_t k = 0; k < job.size(); ++k) s += job[k].train_cpu_seconds;
  return s / static_cast<double>(job.size());
}

Fig2Checkpoints fig2_checkpoints(const Fig2Params& params) {
  const int end = params.samples;
  return {std::max(params.record_every, end / 10), std::max(params.record_every, end / 5), end};
}

namespace {

// the first record at or after sample k (else the last)
size_t fig2_record(const Fig2Result& f2, int k) {
  for (size_t i = 0; i < f2.sample_counts.size(); ++i)
    if (f2.sample_counts[i] >= k) return i;
  return f2.sample_counts.size() - 1;
}

// Where the weighted mean curves of runs a and b first cross (the first sign change of their
// difference, interpolated linearly); +inf if they never do.
double weighted_crossing(const Fig2Result& f2, const NormCurve& a, const NormCurve& b, const std::vector<double>& w) {
  double previous = kNaN;
  for (size_t i = 0; i < f2.sample_counts.size(); ++i) {
    double sum = 0, weight = 0;
    for (size_t r = 0; r < w.size(); ++r) {
      const double d = a.theta_runs[r][i] - b.theta_runs[r][i];
      if (w[r] == 0 || !std::isfinite(d)) continue;
      sum += w[r] * d;
      weight += w[r];
    }
    const double d = weight > 0 ? sum / weight : kNaN;
    if (i > 0 && std::isfinite(previous) && std::isfinite(d) && ((previous < 0) != (d < 0))) {
      const double x0 = f2.sample_counts[i - 1], x1 = f2.sample_counts[i];
      return x0 + (x1 - x0) * previous / (previous - d);
    }
    previous = d;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

double fig2_norm_at(const Fig2Result& f2, const std::string& critic, int k) {
  return f2.curve(critic).theta_norm[fig2_record(f2, k)].mean;
}

std::vector<double> fig2_run_norms(const Fig2Result& f2, const std::string& critic, int k) {
  const size_t i = fig2_record(f2, k);
  std::vector<double> v;
  for (const auto& run : f2.curve(critic).theta_runs) v.push_back(run[i]);
  return v;
}

MeanInterval fig2_crossing_interval(const Fig2Result& f2, const std::string& a, const std::string& b) {
  const NormCurve &ca = f2.curve(a), &cb = f2.curve(b);
  return percentile_bootstrap(ca.theta_runs.size(),
                              [&](const std::vector<double>& w) { return weighted_crossing(f2, ca, cb, w); });
}

std::span<const PaperTime> paper_table1() {
  static const PaperTime times[] = {{"chain", {kNaN, kNaN, 5.27, 3.68}},
                                    {"pendulum", {30.39, 40.34, 127.08, 47.89}},
                                    {"mountain_car", {4.29, 5.16, 10.67, 6.53}}};
  return times;
}

std::string fmt(double x, int digits) {
  if (std::isnan(x)) return "n/a";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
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
