#pragma once
// Internal to paper/: looking results up in a ReportContext (one experiment, one metric at one
// iteration), the paper's own numbers the report compares against (Table I, Fig. 2 checkpoints),
// and the number formatting REPORT.md uses everywhere.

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
/// Iterations of the main experiments on `env` (every algorithm runs the same number); 0 if none.
int task_iterations(const ReportContext& ctx, const std::string& env);
/// The experiment of `variant` ("" = the paper's protocol), or nullptr if it was not run.
const ReportJob* find_job(const ReportContext& ctx, const std::string& variant, const std::string& env,
                          const std::string& backend, const std::string& algorithm);
/// The metric at an iteration of each of the job's non-diverged runs (empty if none).
std::vector<double> metric_runs(const ReportJob* job, int iteration, double IterationMetrics::*field);
/// Mean and interval over the job's non-diverged runs of a metric at an iteration (n = 0 if none).
MeanInterval metric_at(const ReportJob* job, int iteration, double IterationMetrics::*field);
/// Each non-diverged run's mean of the metric over iterations [from, to].
std::vector<double> metric_runs_over(const ReportJob* job, int from, int to, double IterationMetrics::*field);
/// Each non-diverged run's mean over states of P(optimal action | s) at an iteration (chain).
std::vector<double> optimal_action_runs(const ReportJob* job, int iteration);
/// Mean of the metric over iterations [from, to] (each iteration's mean over runs); NaN if none.
double metric_mean_over(const ReportJob* job, int from, int to, double IterationMetrics::*field);
/// Mean over runs of P(optimal action | s) per state at an iteration (chain).
std::vector<double> optimal_action_probability(const ReportJob* job, int iteration);
/// The longest evaluation episode the job can record (its environment's max_episode_steps); inf if unbounded.
double episode_step_cap(const ReportJob* job);
/// Mean over runs of the training CPU seconds; NaN without runs.
double mean_train_seconds(const ReportJob* job);

// --- Fig. 2 --------------------------------------------------------------------------------------
/// The sample counts Fig. 2's claims and numbers are read at.
struct Fig2Checkpoints {
  int early, mid, end;
};
Fig2Checkpoints fig2_checkpoints(const Fig2Params& params);
/// Mean theta norm of `critic` at the first recorded sample count >= k (else the last).
double fig2_norm_at(const Fig2Result& f2, const std::string& critic, int k);

// --- the paper's Table I -------------------------------------------------------------------------
struct PaperTime {
  const char* env;
  double t[4];  ///< seconds of c-pg, rlstd-pg, cipg-rrc, cipg-frrc (kAlgorithms order); NaN = unreadable
};
std::span<const PaperTime> paper_table1();

// --- formatting ---------------------------------------------------------------------------------
/// `digits` significant digits; "n/a" if not finite.
std::string fmt(double x, int digits = 3);
/// "mean [low, high]", just the mean for one run, "n/a" for none.
std::string fmt_mi(const MeanInterval& m, int digits = 3);
/// "P(a > b) = p [low, high]": the probability of improvement of runs `x` of `a` over runs `y` of `b`.
std::string fmt_improvement(const std::string& a, const std::vector<double>& x, const std::string& b,
                            const std::vector<double>& y);
/// "mean m [l, h], IQM q [l, h]" of runs `x` (for skewed metrics such as steps).
std::string fmt_mean_iqm(const std::vector<double>& x, int digits = 4);

}  // namespace cipg::report
