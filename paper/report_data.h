#pragma once
// Internal to paper/: looking results up in a ReportContext (one experiment, one metric at one
// iteration, per run in run order so that runs sharing a seed stay paired), the paper's own numbers
// the report compares against (Table I, Fig. 2 checkpoints), and the number formatting REPORT.md
// uses everywhere.

#include <limits>
#include <span>
#include <string>
#include <vector>

#include "experiments/stats.h"
#include "paper/report.h"

namespace cipg::report {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The paper's four algorithms in its order of presentation (what paper_algorithms() returns).
inline constexpr const char* kAlgorithms[] = {"c-pg", "rlstd-pg", "cipg-rrc", "cipg-frrc"};
/// Every backend an experiment may run on, in the order the report lists them.
inline constexpr const char* kBackends[] = {"analytic", "bullet", "box2d"};

// --- looking results up ------------------------------------------------------------------------
/// One experiment's runs as a claim reads them: in run order, or in the order of a bootstrap
/// resample of the runs (ReportContext::resample). Converts to and from `const ReportJob*`.
struct JobRuns {
  const ReportJob* job = nullptr;
  const std::vector<int>* order = nullptr;  ///< run indices read in turn; nullptr = every run in order

  JobRuns() = default;
  JobRuns(const ReportJob* j) : job(j) {}  // NOLINT: an experiment read as it ran
  JobRuns(const ReportJob* j, const std::vector<int>* o) : job(j), order(o) {}
  operator const ReportJob*() const { return job; }  // NOLINT
  const ReportJob* operator->() const { return job; }
  /// Runs read (0 without a job).
  size_t size() const { return !job ? 0 : order ? order->size() : job->runs.size(); }
  /// The k-th run read.
  const RunResult& operator[](size_t k) const { return job->runs[order ? static_cast<size_t>((*order)[k]) : k]; }
};

/// Iterations of the main experiments on `env` (every algorithm runs the same number); 0 if none.
int task_iterations(const ReportContext& ctx, const std::string& env);
/// The experiment of `variant` ("" = the paper's protocol), or an empty JobRuns if it was not run;
/// a variant that did not rerun `algorithm` reads it from ctx.fallback's variant. Under a bootstrap
/// resample (ctx.resample) its runs are read in the resample's order.
JobRuns find_job(const ReportContext& ctx, const std::string& variant, const std::string& env,
                 const std::string& backend, const std::string& algorithm);
/// The metric at an iteration, one entry per run read (NaN for a diverged run or a missing iteration).
std::vector<double> metric_runs(JobRuns job, int iteration, double IterationMetrics::*field);
/// Mean and interval over the job's non-diverged runs of a metric at an iteration (n = 0 if none).
MeanInterval metric_at(JobRuns job, int iteration, double IterationMetrics::*field);
/// Each run's mean of the metric over iterations [from, to] (NaN for a diverged run).
std::vector<double> metric_runs_over(JobRuns job, int from, int to, double IterationMetrics::*field);
/// Each run's mean over states of P(optimal action | s) at an iteration (chain; NaN for a diverged run).
std::vector<double> optimal_action_runs(JobRuns job, int iteration);
/// P(optimal action | s) at an iteration per state (outer) and run (inner; NaN for a diverged run).
std::vector<std::vector<double>> optimal_action_by_state(JobRuns job, int iteration);
/// Mean of the metric over iterations [from, to] (each iteration's mean over runs); NaN if none.
double metric_mean_over(JobRuns job, int from, int to, double IterationMetrics::*field);
/// Mean over runs of P(optimal action | s) per state at an iteration (chain).
std::vector<double> optimal_action_probability(JobRuns job, int iteration);
/// The longest evaluation episode the job can record (its environment's max_episode_steps); inf if unbounded.
double episode_step_cap(JobRuns job);
/// Each run's training CPU seconds, in run order.
std::vector<double> train_seconds_runs(JobRuns job);
/// Mean over runs of the training CPU seconds; NaN without runs.
double mean_train_seconds(JobRuns job);

// --- Fig. 2 --------------------------------------------------------------------------------------
/// The sample counts Fig. 2's claims and numbers are read at.
struct Fig2Checkpoints {
  int early, mid, end;
};
Fig2Checkpoints fig2_checkpoints(const Fig2Params& params);
/// Mean theta norm of `critic` at the first recorded sample count >= k (else the last).
double fig2_norm_at(const Fig2Result& f2, const std::string& critic, int k);
/// Each run's theta norm of `critic` at the first recorded sample count >= k (else the last).
std::vector<double> fig2_run_norms(const Fig2Result& f2, const std::string& critic, int k);
/// Where the mean curves of critics a and b first cross (Fig2Result::crossings' rule), with a 95%
/// percentile bootstrap interval over runs; a resample whose curves never cross counts as +inf.
MeanInterval fig2_crossing_interval(const Fig2Result& f2, const std::string& a, const std::string& b);

// --- the paper's Table I -------------------------------------------------------------------------
struct PaperTime {
  const char* env;
  double t[4];  ///< seconds of c-pg, rlstd-pg, cipg-rrc, cipg-frrc (kAlgorithms order); NaN = unreadable
};
std::span<const PaperTime> paper_table1();

// --- formatting ---------------------------------------------------------------------------------
/// `digits` significant digits; "inf" / "-inf" for infinities, "n/a" for NaN.
std::string fmt(double x, int digits = 3);
/// "mean [low, high]", just the mean for one run, "n/a" for none.
std::string fmt_mi(const MeanInterval& m, int digits = 3);
/// "P(a > b) = p [low, high]": the probability of improvement of runs `x` of `a` over runs `y` of `b`.
std::string fmt_improvement(const std::string& a, const std::vector<double>& x, const std::string& b,
                            const std::vector<double>& y);
/// "mean m [l, h], IQM q [l, h]" of runs `x` (for skewed metrics such as steps).
std::string fmt_mean_iqm(const std::vector<double>& x, int digits = 4);

}  // namespace cipg::report
