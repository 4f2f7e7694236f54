#include "paper/claims.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>

#include "paper/report_data.h"

namespace cipg::report {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Bounds kNonNegative{0, kInf};
constexpr Bounds kUnit{0, 1};
/// "about x" in the paper: within a factor 1.5 of x (both ways).
constexpr double kAboutFactor = 1.5;
/// Fig. 2's one rule for "grows" and "stays flat": the per-run ratio of the norm at the end to the
/// norm at a tenth of the samples, against 1 +- kFlatBand.
constexpr double kFlatBand = 0.1;
/// "success 1" / "100% success": a mean success rate of at least 0.99.
constexpr double kAllSucceed = 0.99;
/// "better than RLSTD-PG" on the pendulum: at least 10% more balancing steps.
constexpr double kBetterMargin = 1.1;

const char* const kLsBased[] = {"rlstd-pg", "cipg-rrc", "cipg-frrc"};

// --- building outcomes ------------------------------------------------------------------------------
class Outcome {
 public:
  void add(std::string label, const MeanInterval& value, const Region& region) {
    parts_.push_back({std::move(label), value, region, judge(value, region)});
  }
  void note(const std::string& text) { notes_ += (notes_.empty() ? "" : "; ") + text; }
  /// Every part in its region.
  ClaimOutcome all() {
    std::vector<Verdict> v;
    for (const auto& p : parts_) v.push_back(p.verdict);
    return finish(all_of(v));
  }
  ClaimOutcome finish(Verdict v) {
    ClaimOutcome o{std::move(parts_), std::move(notes_), v, {}};
    return o;
  }

 private:
  std::vector<ClaimPart> parts_;
  std::string notes_;
};

ClaimOutcome not_comparable(std::string why) {
  ClaimOutcome o;
  o.why_not_comparable = std::move(why);
  return o;
}

// the experiments ran fewer iterations than the claim reads
std::optional<ClaimOutcome> too_few(int iterations) {
  return not_comparable("profile has " + std::to_string(iterations) + " iterations");
}

JobRuns job_of(const ReportContext& ctx, const std::string& v, const Claim& c, const char* algorithm) {
  return find_job(ctx, v, c.task, c.backend, algorithm);
}

// The jobs of `algorithms` for claim c, or nullopt when one is missing (the claim was not run there).
template <size_t N>
std::optional<std::array<JobRuns, N>> jobs_of(const ReportContext& ctx, const std::string& v, const Claim& c,
                                               const char* const (&algorithms)[N]) {
  std::array<JobRuns, N> out;
  for (size_t i = 0; i < N; ++i) {
    out[i] = job_of(ctx, v, c, algorithms[i]);
    if (!out[i]) return std::nullopt;
  }
  return out;
}

int fewest_iterations(std::span<const JobRuns> jobs) {
  int its = std::numeric_limits<int>::max();
  for (const JobRuns& j : jobs) its = std::min(its, j->spec.iterations);
  return its;
}

Bounds steps_bounds(const JobRuns& j) { return {0, episode_step_cap(j)}; }

std::string after(int iteration) { return " after " + std::to_string(iteration); }

// "P(a > b) p [low, high]" on paired runs (a note: it does not decide)
std::string paired_improvement_note(const std::string& a, const std::vector<double>& x, const std::string& b,
                                    const std::vector<double>& y) {
  return "P(" + a + " > " + b + ", paired) " + fmt_mi(paired_improvement_interval(x, y), 2);
}

// The first of `algorithms` minus each of the others, paired by seed, on each run's value that
// `read(job, iteration)` returns at `at(iterations)` (the claim needs at least `needed` iterations);
// `what` names the statistic in the labels. The paired probability of improvement is a note.
template <size_t N>
std::optional<ClaimOutcome> first_minus_others(const ReportContext& ctx, const std::string& v, const Claim& c,
                                               const char* const (&algorithms)[N], int needed,
                                               const std::function<int(int iterations)>& at,
                                               const std::function<std::vector<double>(const JobRuns&, int)>& read,
                                               const std::string& what) {
  const auto jobs = jobs_of(ctx, v, c, algorithms);
  if (!jobs) return std::nullopt;
  const int its = fewest_iterations(*jobs);
  if (its < needed) return too_few(its);
  const int it = at(its);
  const std::vector<double> first = read((*jobs)[0], it);
  Outcome o;
  for (size_t i = 1; i < N; ++i) {
    const std::vector<double> other = read((*jobs)[i], it);
    o.add(std::string(algorithms[0]) + " - " + algorithms[i] + ": " + what + after(it),
          paired_difference_interval(first, other), c.regions[0].region);
    o.note(paired_improvement_note(algorithms[0], first, algorithms[i], other));
  }
  return o.all();
}

std::function<std::vector<double>(const JobRuns&, int)> metric(double IterationMetrics::*field) {
  return [field](const JobRuns& j, int it) { return metric_runs(j, it, field); };
}

// --- Fig. 2: norms of the critics' weights under a uniform random policy (checks) -----------------
// Each run's ratio of its norm at the end to its norm at a tenth of the samples.
std::vector<double> norm_ratios(const ReportContext& ctx, const std::string& critic) {
  const Fig2Checkpoints k = fig2_checkpoints(ctx.fig2_params);
  const std::vector<double> end = fig2_run_norms(*ctx.fig2, critic, k.end), start = fig2_run_norms(*ctx.fig2, critic, k.early);
  std::vector<double> r;
  for (size_t i = 0; i < end.size(); ++i) r.push_back(end[i] / start[i]);
  return r;
}

std::optional<ClaimOutcome> fig2_norms(const ReportContext& ctx, const std::string&, const Claim& c,
                                       std::initializer_list<const char*> critics) {
  const Fig2Checkpoints k = fig2_checkpoints(ctx.fig2_params);
  Outcome o;
  for (const char* critic : critics)
    o.add(std::string(critic) + ": norm at " + std::to_string(k.end) + " / at " + std::to_string(k.early),
          studentized_mean_interval(norm_ratios(ctx, critic), kNonNegative), c.regions[0].region);
  return o.all();
}

// RC crosses `others` near k = 2000: the crossing sample of the mean curves, with a percentile
// bootstrap interval over runs (a resample that never crosses counts as crossing at infinity)
ClaimCheck fig2_crossing(std::vector<std::string> others) {
  return [others](const ReportContext& ctx, const std::string&, const Claim& c) -> std::optional<ClaimOutcome> {
    const int k_end = fig2_checkpoints(ctx.fig2_params).end;
    if (k_end < 2500) return not_comparable("profile stops at " + std::to_string(k_end) + " samples");
    Outcome o;
    for (const auto& b : others) o.add("RC x " + b + ": crossing sample", fig2_crossing_interval(*ctx.fig2, "rc", b),
                                       c.regions[0].region);
    return o.all();
  };
}

// --- Figs. 3-4: chain walk ------------------------------------------------------------------------
std::optional<ClaimOutcome> chain_ls_mse_after_4(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const auto jobs = jobs_of(ctx, v, c, kLsBased);
  if (!jobs) return std::nullopt;
  if (fewest_iterations(*jobs) < 4) return too_few(fewest_iterations(*jobs));
  Outcome o;
  for (size_t i = 0; i < jobs->size(); ++i)
    o.add(std::string(kLsBased[i]) + ": mean MSE" + after(4),
          studentized_mean_interval(metric_runs((*jobs)[i], 4, &IterationMetrics::mse_vstar), kNonNegative),
          c.regions[0].region);
  return o.all();
}

std::optional<ClaimOutcome> chain_cpg_mse_after_20(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const JobRuns cpg = job_of(ctx, v, c, "c-pg");
  if (!cpg) return std::nullopt;
  if (cpg->spec.iterations < 20) return too_few(cpg->spec.iterations);
  Outcome o;
  o.add("c-pg: mean MSE" + after(20),
        studentized_mean_interval(metric_runs(cpg, 20, &IterationMetrics::mse_vstar), kNonNegative), c.regions[0].region);
  return o.all();
}

// at the last iteration: c-PG's MSE minus each LS-based algorithm's, on the runs that share a seed
std::optional<ClaimOutcome> chain_ls_below_cpg(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const char* const algorithms[] = {"c-pg", "rlstd-pg", "cipg-rrc", "cipg-frrc"};
  return first_minus_others(ctx, v, c, algorithms, 1, [](int its) { return its; }, metric(&IterationMetrics::mse_vstar),
                            "mean MSE difference");
}

// per state: mean over runs of P(optimal action | s) after 6; the claim needs 90% of the states
std::optional<ClaimOutcome> chain_rrc_near_optimal_after_6(const ReportContext& ctx, const std::string& v,
                                                           const Claim& c) {
  const JobRuns rrc = job_of(ctx, v, c, "cipg-rrc");
  if (!rrc) return std::nullopt;
  if (rrc->spec.iterations < 6) return too_few(rrc->spec.iterations);
  const std::vector<std::vector<double>> per_state = optimal_action_by_state(rrc, 6);
  if (per_state.empty()) return not_comparable("no policy recorded");
  std::vector<Verdict> states;
  int inside = 0, outside = 0;
  double lowest = 1;
  for (const auto& runs : per_state) {
    const MeanInterval m = studentized_mean_interval(runs, kUnit);
    states.push_back(judge(m, c.regions[0].region));
    inside += states.back() == Verdict::reproduced ? 1 : 0;
    outside += states.back() == Verdict::not_reproduced ? 1 : 0;
    lowest = std::min(lowest, m.mean);
  }
  const size_t need = (9 * per_state.size() + 9) / 10;  // at least 90% of the states, rounded up
  Outcome o;
  o.note(std::to_string(inside) + " of " + std::to_string(per_state.size()) + " states inside, " +
         std::to_string(outside) + " outside, " + std::to_string(per_state.size() - inside - outside) +
         " straddling (need " + std::to_string(need) + " inside); lowest mean " + fmt(lowest));
  return o.finish(at_least(states, need));
}

// after 2: CIPG-RRC's mean over states of P(optimal action) minus each other's, paired
std::optional<ClaimOutcome> chain_rrc_best_after_2(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const char* const algorithms[] = {"cipg-rrc", "rlstd-pg", "c-pg"};
  return first_minus_others(ctx, v, c, algorithms, 2, [](int) { return 2; },
                            [](const JobRuns& j, int it) { return optimal_action_runs(j, it); },
                            "mean P(optimal) difference");
}

// --- Figs. 6-7: inverted pendulum ----------------------------------------------------------------------
std::optional<ClaimOutcome> pendulum_rrc_steps_30(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const JobRuns rrc = job_of(ctx, v, c, "cipg-rrc");
  if (!rrc) return std::nullopt;
  if (rrc->spec.iterations < 30) return too_few(rrc->spec.iterations);
  const std::vector<double> runs = metric_runs(rrc, 30, &IterationMetrics::mean_steps);
  Outcome o;
  o.add("cipg-rrc: mean steps" + after(30), studentized_mean_interval(runs, steps_bounds(rrc)), c.regions[0].region);
  o.note("IQM " + fmt_mi(iqm_interval(runs), 4));
  return o.all();
}

std::optional<ClaimOutcome> pendulum_rrc_success_30(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const JobRuns rrc = job_of(ctx, v, c, "cipg-rrc");
  if (!rrc) return std::nullopt;
  if (rrc->spec.iterations < 30) return too_few(rrc->spec.iterations);
  Outcome o;
  o.add("cipg-rrc: mean success" + after(30),
        studentized_mean_interval(metric_runs(rrc, 30, &IterationMetrics::success_rate), kUnit), c.regions[0].region);
  return o.all();
}

// at min(30, last): CIPG-RRC's success rate minus each other's, paired
std::optional<ClaimOutcome> pendulum_rrc_highest(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const char* const algorithms[] = {"cipg-rrc", "c-pg", "rlstd-pg", "cipg-frrc"};
  return first_minus_others(ctx, v, c, algorithms, 30, [](int) { return 30; }, metric(&IterationMetrics::success_rate),
                            "mean success difference");
}

// each run's mean steps over iterations 15..last: CIPG-FRRC (and c-PG) minus 1.1 x RLSTD-PG, paired
std::optional<ClaimOutcome> pendulum_better_than_rlstd(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const char* const algorithms[] = {"rlstd-pg", "cipg-frrc", "c-pg"};
  const auto jobs = jobs_of(ctx, v, c, algorithms);
  if (!jobs) return std::nullopt;
  const int its = fewest_iterations(*jobs);
  if (its < 15) return too_few(its);
  std::vector<double> rl = metric_runs_over((*jobs)[0], 15, its, &IterationMetrics::mean_steps);
  std::vector<double> scaled = rl;
  for (double& x : scaled) x *= kBetterMargin;
  Outcome o;
  for (size_t i = 1; i < jobs->size(); ++i) {
    const std::vector<double> other = metric_runs_over((*jobs)[i], 15, its, &IterationMetrics::mean_steps);
    o.add(std::string(algorithms[i]) + " - " + fmt(kBetterMargin) + " x rlstd-pg: mean steps over iterations 15-" +
              std::to_string(its),
          paired_difference_interval(other, scaled), c.regions[0].region);
    o.note(std::string(algorithms[i]) + " " + fmt(finite_mean(other), 4) + " vs rlstd-pg " + fmt(finite_mean(rl), 4));
  }
  return o.all();
}

// --- Figs. 9-10: mountain car ----------------------------------------------------------------------------
std::optional<ClaimOutcome> car_ls_after_3(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const auto jobs = jobs_of(ctx, v, c, kLsBased);
  if (!jobs) return std::nullopt;
  if (fewest_iterations(*jobs) < 3) return too_few(fewest_iterations(*jobs));
  Outcome o;
  for (size_t i = 0; i < jobs->size(); ++i) {
    const JobRuns& j = (*jobs)[i];
    const std::vector<double> steps = metric_runs(j, 3, &IterationMetrics::mean_steps);
    o.add(std::string(kLsBased[i]) + ": mean steps" + after(3), studentized_mean_interval(steps, steps_bounds(j)),
          c.regions[0].region);
    o.add(std::string(kLsBased[i]) + ": mean success" + after(3),
          studentized_mean_interval(metric_runs(j, 3, &IterationMetrics::success_rate), kUnit), c.regions[1].region);
    o.note(std::string(kLsBased[i]) + " IQM steps " + fmt_mi(iqm_interval(steps), 4));
  }
  return o.all();
}

std::optional<ClaimOutcome> car_success_after_2(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const char* const algorithms[] = {"cipg-rrc", "rlstd-pg"};
  const auto jobs = jobs_of(ctx, v, c, algorithms);
  if (!jobs) return std::nullopt;
  if (fewest_iterations(*jobs) < 2) return too_few(fewest_iterations(*jobs));
  Outcome o;
  for (size_t i = 0; i < jobs->size(); ++i)
    o.add(std::string(algorithms[i]) + ": mean success" + after(2),
          studentized_mean_interval(metric_runs((*jobs)[i], 2, &IterationMetrics::success_rate), kUnit),
          c.regions[0].region);
  return o.all();
}

std::optional<ClaimOutcome> car_cpg_after_7(const ReportContext& ctx, const std::string& v, const Claim& c) {
  const JobRuns cpg = job_of(ctx, v, c, "c-pg");
  if (!cpg) return std::nullopt;
  if (cpg->spec.iterations < 7) return too_few(cpg->spec.iterations);
  const std::vector<double> steps = metric_runs(cpg, 7, &IterationMetrics::mean_steps);
  Outcome o;
  o.add("c-pg: mean steps" + after(7), studentized_mean_interval(steps, steps_bounds(cpg)), c.regions[0].region);
  o.add("c-pg: mean success" + after(7),
        studentized_mean_interval(metric_runs(cpg, 7, &IterationMetrics::success_rate), kUnit), c.regions[1].region);
  o.note("IQM steps " + fmt_mi(iqm_interval(steps), 4));
  return o.all();
}

// --- Table I: training time (checks) -----------------------------------------------------------------
using Pair = std::pair<const char*, const char*>;

// In each pair (slower, cheaper) the first costs more training CPU time per run than the second, on
// the runs that share a seed.
ClaimCheck costs_more(std::vector<Pair> pairs) {
  return [pairs](const ReportContext& ctx, const std::string& v, const Claim& c) -> std::optional<ClaimOutcome> {
    Outcome o;
    for (const auto& [slower, cheaper] : pairs) {
      const JobRuns s = job_of(ctx, v, c, slower), q = job_of(ctx, v, c, cheaper);
      if (!s || !q) return std::nullopt;
      const std::vector<double> ts = train_seconds_runs(s), tq = train_seconds_runs(q);
      o.add(std::string(slower) + " - " + cheaper + ": training CPU s per run", paired_difference_interval(ts, tq),
            c.regions[0].region);
      o.note(std::string(slower) + " / " + cheaper + " " + fmt(finite_mean(ts) / finite_mean(tq)));
    }
    return o.all();
  };
}

// the claims of the paper's three tasks on one backend
std::vector<Claim> pendulum_claims(const std::string& backend) {
  const std::string tag = " [" + backend + "]", key = backend == "analytic" ? "" : "-" + backend;
  return {
      {"fig6-rrc-steps-30" + key, "Fig. 6" + tag, "CIPG-RRC balances about 2800 steps on average after 30 iterations",
       "about 2800", ClaimKind::learning_curve,
       {{"CIPG-RRC's mean balancing steps after 30", Region::about(2800, kAboutFactor)}}, "", pendulum_rrc_steps_30},
      {"fig7-rrc-success-30" + key, "Fig. 7" + tag, "CIPG-RRC success rate about 0.9 after 30 iterations",
       "about 0.9", ClaimKind::learning_curve,
       {{"CIPG-RRC's mean success rate after 30", Region::about(0.9, kAboutFactor)}}, "", pendulum_rrc_success_30},
      {"fig7-rrc-highest" + key, "Fig. 7" + tag, "CIPG-RRC's success rate is higher than any other algorithm's",
       "highest", ClaimKind::learning_curve,
       {{"CIPG-RRC's success rate after 30 minus each other's (paired by seed)", Region::above(0)}}, "",
       pendulum_rrc_highest},
      {"fig6-better-than-rlstd" + key, "Fig. 6" + tag,
       "CIPG-FRRC and c-PG perform better than RLSTD-PG after 15 iterations", "better", ClaimKind::learning_curve,
       {{"mean steps over iterations 15-last of CIPG-FRRC (and c-PG) minus 1.1 x RLSTD-PG's (paired; at least 10% "
         "more)",
         Region::above(0)}},
       "", pendulum_better_than_rlstd},
  };
}

std::vector<Claim> mountain_car_claims(const std::string& backend) {
  const std::string tag = " [" + backend + "]", key = backend == "analytic" ? "" : "-" + backend;
  return {
      {"fig9-ls-under-800-3" + key, "Figs. 9-10" + tag,
       "LS-based algorithms need under 800 steps with 100% success after 3 iterations", "< 800 steps, success 1",
       ClaimKind::learning_curve,
       {{"mean steps after 3 (each LS-based algorithm)", Region::below(800)},
        {"mean success rate after 3", Region::between(kAllSucceed, 1)}},
       "", car_ls_after_3},
      {"fig10-success-1-after-2" + key, "Fig. 10" + tag, "CIPG-RRC and RLSTD-PG reach success 1 after 2 iterations",
       "1", ClaimKind::learning_curve,
       {{"mean success rate after 2 (each)", Region::between(kAllSucceed, 1)}}, "", car_success_after_2},
      {"fig9-cpg-after-7" + key, "Figs. 9-10" + tag,
       "c-PG needs more than 7 iterations to reach about 1200 steps and 93.8% success", "about 1200 steps, 0.938",
       ClaimKind::learning_curve,
       {{"c-PG's mean steps after 7", Region::about(1200, kAboutFactor)},
        {"c-PG's mean success rate after 7 (0.938 +- 0.1)", Region::between(0.938 - 0.1, 1)}},
       "", car_cpg_after_7},
  };
}

}  // namespace

std::string outcome_text(const ClaimOutcome& o) {
  std::string text;
  for (const ClaimPart& p : o.parts) text += (text.empty() ? "" : "; ") + p.label + " " + fmt_mi(p.value, 4);
  if (!o.notes.empty()) text += (text.empty() ? "" : "; ") + o.notes;
  return text.empty() ? "n/a" : text;
}

std::string verdict_text(const ClaimOutcome& o) {
  if (o.verdict == Verdict::not_comparable)
    return "not comparable" + (o.why_not_comparable.empty() ? std::string() : " (" + o.why_not_comparable + ")");
  return verdict_name(o.verdict);
}

std::string regions_text(const Claim& c) {
  std::string text;
  for (const ClaimRegion& r : c.regions) text += (text.empty() ? "" : "; ") + r.statistic + " " + r.region.text();
  if (!c.rule.empty()) text += "; " + c.rule;
  return text;
}

std::vector<Claim> paper_claims() {
  const Region crossing = Region::between(1500, 2500);
  std::vector<Claim> table = {
      {"fig2-grow", "Fig. 2", "RLSTD (xi 0.2) and RC (xi 0.2) norms grow with the number of samples",
       "grow over 0..5000 samples", ClaimKind::check,
       {{"each run's norm at 5000 / at 500 samples, mean over runs", Region::above(1 + kFlatBand)}}, "",
       [](const ReportContext& ctx, const std::string& v, const Claim& c) {
         return fig2_norms(ctx, v, c, {"rlstd", "rc"});
       }},
      {"fig2-flat", "Fig. 2", "RRC and FRRC (xi 1e-4) norms stay flat", "almost invariant", ClaimKind::check,
       {{"each run's norm at 5000 / at 500 samples, mean over runs", Region::between(1 - kFlatBand, 1 + kFlatBand)}},
       "", [](const ReportContext& ctx, const std::string& v, const Claim& c) {
         return fig2_norms(ctx, v, c, {"rrc", "frrc"});
       }},
      {"fig2-cross", "Fig. 2",
       "RC, RRC and FRRC curves cross near k = 2000 (FRRC weight 2n xi, the default; RC x RRC is exact: both solve "
       "the same system at k = 1999)",
       "k = 2000", ClaimKind::check, {{"crossing sample of the mean curves", crossing}}, "",
       fig2_crossing({"rrc", "frrc"})},
      {"fig2-cross-literal", "Fig. 2",
       "RC and FRRC cross near k = 2000 with FRRC's weight xi read literally (a ridge 2n times weaker: it cannot "
       "cross)",
       "k = 2000", ClaimKind::diagnostic, {{"crossing sample of the mean curves", crossing}}, "",
       fig2_crossing({"frrc-literal"})},
      {"fig3-ls-mse-4", "Fig. 3", "LS-based algorithms' MSE about 0.2 after 4 iterations", "about 0.2",
       ClaimKind::learning_curve,
       {{"mean MSE after 4 (each LS-based algorithm)", Region::about(0.2, kAboutFactor)}}, "", chain_ls_mse_after_4},
      {"fig3-cpg-mse-20", "Fig. 3", "c-PG's MSE about 0.7 after 20 iterations", "about 0.7",
       ClaimKind::learning_curve, {{"c-PG's mean MSE after 20", Region::about(0.7, kAboutFactor)}}, "",
       chain_cpg_mse_after_20},
      {"fig3-ls-below-cpg", "Fig. 3", "LS-based algorithms have smaller MSE than c-PG", "smaller",
       ClaimKind::learning_curve,
       {{"c-PG's MSE minus each LS-based algorithm's after the last iteration (paired by seed)", Region::above(0)}},
       "", chain_ls_below_cpg},
      {"fig4-rrc-near-optimal-6", "Fig. 4", "CIPG-RRC near-optimal after 6 iterations", "near optimal",
       ClaimKind::learning_curve, {{"mean P(optimal action given s) after 6, per state", Region::between(0.9, 1)}},
       "in at least 90% of the states", chain_rrc_near_optimal_after_6},
      {"fig4-rrc-best-2", "Fig. 4", "CIPG-RRC's policy is the best of CIPG-RRC, RLSTD-PG and c-PG after 2 iterations",
       "best", ClaimKind::learning_curve,
       {{"CIPG-RRC's mean over states of P(optimal action) after 2 minus each other's (paired)", Region::above(0)}},
       "", chain_rrc_best_after_2},
  };
  for (auto& c : table) {
    c.task = c.figure == "Fig. 2" ? "" : "chain";
    c.backend = c.task.empty() ? "" : "analytic";
  }
  table[4].last_iteration = 4;
  table[5].last_iteration = 20;
  table[6].last_iteration = 20;
  table[7].last_iteration = 6;
  table[8].last_iteration = 2;
  auto add_on = [&](std::vector<Claim> claims, const char* task, const char* backend, std::vector<int> last) {
    for (size_t i = 0; i < claims.size(); ++i) {
      claims[i].task = task;
      claims[i].backend = backend;
      claims[i].last_iteration = last[i];
      table.push_back(std::move(claims[i]));
    }
  };
  for (const char* backend : {"analytic", "bullet"}) add_on(pendulum_claims(backend), "pendulum", backend, {30, 30, 30, 30});
  for (const char* backend : {"analytic", "box2d"}) add_on(mountain_car_claims(backend), "mountain_car", backend, {3, 2, 7});
  // Table I: what the paper's own seconds say, per task (chain: only the digits that are legible)
  for (const char* backend : kBackends) {
    const std::string tag = " [" + std::string(backend) + "]", key = std::string(backend) == "analytic" ? "" : std::string("-") + backend;
    const Region more = Region::above(0);
    const std::vector<ClaimRegion> regions = {{"paired difference of training CPU seconds per run", more}};
    add_on({{"table1-chain" + key, "Table I" + tag,
             "chain: CIPG-FRRC is the cheapest (the legible digits: c-PG 5.x, RLSTD-PG 5.x, CIPG-RRC 5.27, CIPG-FRRC "
             "3.685 s; c-PG and RLSTD-PG read about 5.5 and 5.9 s, above CIPG-RRC, so the paper does not claim "
             "CIPG-RRC is the most expensive there)",
             "3.685 s, the smallest", ClaimKind::check, regions, "each of the other three minus CIPG-FRRC",
             costs_more({{"c-pg", "cipg-frrc"}, {"rlstd-pg", "cipg-frrc"}, {"cipg-rrc", "cipg-frrc"}})}},
           "chain", backend, {0});
    for (const PaperTime& pt : paper_table1()) {
      if (std::string(pt.env) == "chain") continue;
      add_on({{"table1-" + std::string(pt.env) + key, "Table I" + tag,
               std::string(pt.env) + ": CIPG-RRC is the most expensive and CIPG-FRRC cheaper than it",
               fmt(pt.t[0], 4) + " / " + fmt(pt.t[1], 4) + " / " + fmt(pt.t[2], 5) + " / " + fmt(pt.t[3], 4) +
                   " s (c-PG / RLSTD-PG / CIPG-RRC / CIPG-FRRC)",
               ClaimKind::check,
               {{"paired difference of training CPU seconds per run", more}}, "CIPG-RRC minus each of the other three",
               costs_more({{"cipg-rrc", "c-pg"}, {"cipg-rrc", "rlstd-pg"}, {"cipg-rrc", "cipg-frrc"}})}},
             pt.env, backend, {0});
    }
  }
  return table;
}

std::vector<EvaluatedClaim> evaluate_claims(const std::vector<Claim>& table, const ReportContext& ctx,
                                            const std::vector<std::string>& variants) {
  std::vector<EvaluatedClaim> out;
  for (const Claim& c : table) {
    EvaluatedClaim e{&c, {}};
    bool any = false;
    for (const std::string& v : variants) {
      e.outcomes.push_back(c.check(ctx, v, c));
      any = any || e.outcomes.back().has_value();
    }
    if (any) out.push_back(std::move(e));
  }
  return out;
}

}  // namespace cipg::report
