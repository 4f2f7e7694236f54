#include "paper/claims.h"

#include <algorithm>
#include <cmath>

#include "paper/readings.h"
#include "paper/report_data.h"

namespace cipg::report {
namespace {

// --- verdict rules -------------------------------------------------------------------------------
ClaimOutcome judged(std::string ours, bool reproduced) {
  return {std::move(ours), reproduced ? Verdict::reproduced : Verdict::not_reproduced, {}};
}

ClaimOutcome not_comparable(std::string ours, std::string why) {
  return {std::move(ours), Verdict::not_comparable, std::move(why)};
}

// judged only when the profile ran at least `needed` iterations (`its`)
ClaimOutcome judged_after(std::string ours, int its, int needed, bool reproduced) {
  if (its < needed) return not_comparable(std::move(ours), "profile has " + std::to_string(its) + " iterations");
  return judged(std::move(ours), reproduced);
}

// "about x" rule: within a factor 1.5 of the paper's value
bool about(double ours, double paper) { return std::isfinite(ours) && ours >= paper / 1.5 && ours <= paper * 1.5; }

// "a, b" joined with `sep`
void append(std::string& list, const std::string& sep, const std::string& item) {
  list += (list.empty() ? "" : sep) + item;
}

// --- Fig. 2: norms of the critics' weights under a uniform random policy -------------------------
std::optional<ClaimOutcome> fig2_norms_grow(const ReportContext& ctx, const std::string&) {
  const Fig2Result& f2 = *ctx.fig2;
  const Fig2Checkpoints k = fig2_checkpoints(ctx.fig2_params);
  const double rl = fig2_norm_at(f2, "rlstd", k.end) / fig2_norm_at(f2, "rlstd", k.early);
  const double rc = fig2_norm_at(f2, "rc", k.end) / fig2_norm_at(f2, "rc", k.early);
  return judged("theta norm ratio " + std::to_string(k.end) + "/" + std::to_string(k.early) + " samples: RLSTD " +
                    fmt(rl) + ", RC " + fmt(rc),
                rl > 1.02 && rc > 1.02);
}

std::optional<ClaimOutcome> fig2_norms_flat(const ReportContext& ctx, const std::string&) {
  const Fig2Result& f2 = *ctx.fig2;
  const Fig2Checkpoints k = fig2_checkpoints(ctx.fig2_params);
  std::string ours;
  bool flat = true;
  for (const char* c : {"rrc", "frrc", "frrc-literal"}) {
    const double change = fig2_norm_at(f2, c, k.end) / fig2_norm_at(f2, c, k.mid) - 1;
    append(ours, ", ", std::string(c) + " " + fmt(100 * change, 2) + "%");
    flat = flat && std::fabs(change) < 0.15;
  }
  return judged("change from " + std::to_string(k.mid) + " to " + std::to_string(k.end) + " samples: " + ours, flat);
}

// RC crosses RRC and `frrc` (one of the FRRC curves) near k = 2000
ClaimCheck fig2_crossing(std::string frrc) {
  return [frrc](const ReportContext& ctx, const std::string&) -> std::optional<ClaimOutcome> {
    const Fig2Result& f2 = *ctx.fig2;
    const int k_end = fig2_checkpoints(ctx.fig2_params).end;
    auto crossing = [&](const std::string& a, const std::string& b) {
      for (const auto& c : f2.crossings)
        if (c.a == a && c.b == b) return c.sample;
      return -1.0;
    };
    auto text = [](double x) { return x < 0 ? std::string("none") : fmt(x, 4); };
    const double x1 = crossing("rc", "rrc"), x2 = crossing("rc", frrc);
    const bool near = x1 >= 1500 && x1 <= 2500 && x2 >= 1500 && x2 <= 2500;
    std::string ours = "RC x RRC at " + text(x1) + ", RC x " + frrc + " at " + text(x2);
    if (k_end < 2500) return not_comparable(std::move(ours), "profile stops at " + std::to_string(k_end) + " samples");
    return judged(std::move(ours), near);
  };
}

// --- Figs. 3-4: chain walk ------------------------------------------------------------------------
const ReportJob* chain(const ReportContext& ctx, const std::string& v, const char* algorithm) {
  return find_job(ctx, v, "chain", "analytic", algorithm);
}

std::optional<ClaimOutcome> chain_ls_mse_after_4(const ReportContext& ctx, const std::string& v) {
  std::string ours;
  bool ok = true;
  for (const char* a : {"rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
    const MeanInterval m = metric_at(chain(ctx, v, a), 4, &IterationMetrics::mse_vstar);
    append(ours, "; ", std::string(a) + " " + fmt_mi(m));
    ok = ok && about(m.mean, 0.2);
  }
  return judged_after(ours, task_iterations(ctx, "chain"), 4, ok);
}

std::optional<ClaimOutcome> chain_cpg_mse_after_20(const ReportContext& ctx, const std::string& v) {
  const MeanInterval cpg = metric_at(chain(ctx, v, "c-pg"), 20, &IterationMetrics::mse_vstar);
  return judged_after("c-pg " + fmt_mi(cpg), task_iterations(ctx, "chain"), 20, about(cpg.mean, 0.7));
}

std::optional<ClaimOutcome> chain_ls_below_cpg(const ReportContext& ctx, const std::string& v) {
  const int its = task_iterations(ctx, "chain");
  std::string ls_vs;
  bool smaller = true;
  const double cpg_end = metric_at(chain(ctx, v, "c-pg"), its, &IterationMetrics::mse_vstar).mean;
  const std::vector<double> cpg_runs = metric_runs(chain(ctx, v, "c-pg"), its, &IterationMetrics::mse_vstar);
  std::string improvements;
  for (const char* a : {"rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
    const std::vector<double> runs = metric_runs(chain(ctx, v, a), its, &IterationMetrics::mse_vstar);
    const double mse = mean_interval(runs).mean;
    append(ls_vs, ", ", std::string(a) + " " + fmt(mse));
    append(improvements, "; ", fmt_improvement("c-pg", cpg_runs, a, runs));
    smaller = smaller && mse < cpg_end;
  }
  return judged(
      "MSE after iteration " + std::to_string(its) + ": " + ls_vs + " vs c-pg " + fmt(cpg_end) + "; " + improvements,
      smaller);
}

std::optional<ClaimOutcome> chain_rrc_near_optimal_after_6(const ReportContext& ctx, const std::string& v) {
  const auto p6 = optimal_action_probability(chain(ctx, v, "cipg-rrc"), 6);
  int good = 0;
  double worst = 1;
  for (double p : p6) {
    good += p >= 0.9 ? 1 : 0;
    worst = std::min(worst, p);
  }
  return judged_after(p6.empty() ? "n/a"
                                 : std::to_string(good) + " of " + std::to_string(p6.size()) +
                                       " states have P(optimal) >= 0.9; lowest " + fmt(worst),
                      task_iterations(ctx, "chain"), 6, good * 10 >= 9 * static_cast<int>(p6.size()));
}

// "best" is a claim about runs: P(CIPG-RRC's run beats the other's) > 1/2 against each other
std::optional<ClaimOutcome> chain_rrc_best_after_2(const ReportContext& ctx, const std::string& v) {
  const std::vector<double> rrc = optimal_action_runs(chain(ctx, v, "cipg-rrc"), 2);
  std::string means = "cipg-rrc " + fmt(mean_interval(rrc).mean), improvements;
  bool best = !rrc.empty();
  for (const char* a : {"rlstd-pg", "c-pg"}) {
    const std::vector<double> other = optimal_action_runs(chain(ctx, v, a), 2);
    append(means, ", ", std::string(a) + " " + fmt(mean_interval(other).mean));
    append(improvements, "; ", fmt_improvement("cipg-rrc", rrc, a, other));
    best = best && probability_of_improvement(rrc, other) > 0.5;
  }
  return judged_after("mean over states of P(optimal action): " + means + "; " + improvements,
                      task_iterations(ctx, "chain"), 2, best);
}

// --- per-backend claims ------------------------------------------------------------------------------
// A check of the experiments on one backend.
using BackendCheck = std::optional<ClaimOutcome> (*)(const ReportContext&, const std::string& backend,
                                                     const std::string& v);

// `check` on `backend`, applying when CIPG-RRC ran on `env` there.
ClaimCheck when_ran(std::string env, std::string backend, BackendCheck check) {
  return [env, backend, check](const ReportContext& ctx, const std::string& v) -> std::optional<ClaimOutcome> {
    if (!find_job(ctx, v, env, backend, "cipg-rrc")) return std::nullopt;
    return check(ctx, backend, v);
  };
}

const ReportJob* pend(const ReportContext& ctx, const std::string& backend, const std::string& v,
                      const char* algorithm) {
  return find_job(ctx, v, "pendulum", backend, algorithm);
}

const ReportJob* car(const ReportContext& ctx, const std::string& backend, const std::string& v,
                     const char* algorithm) {
  return find_job(ctx, v, "mountain_car", backend, algorithm);
}

// --- Figs. 6-7: inverted pendulum, per backend ------------------------------------------------------
// The pendulum claims on `backend`; each applies when CIPG-RRC ran there.
std::vector<Claim> pendulum_claims(const std::string& backend) {
  const std::string tag = " [" + backend + "]";
  auto on = [&](BackendCheck check) { return when_ran("pendulum", backend, check); };
  return {
      {"Fig. 6" + tag, "CIPG-RRC balances about 2800 steps on average after 30 iterations", "about 2800",
       on([](const ReportContext& ctx, const std::string& b, const std::string& v) -> std::optional<ClaimOutcome> {
         const std::vector<double> runs = metric_runs(pend(ctx, b, v, "cipg-rrc"), 30, &IterationMetrics::mean_steps);
         return judged_after(fmt_mean_iqm(runs), task_iterations(ctx, "pendulum"), 30,
                             about(mean_interval(runs).mean, 2800));
       })},
      {"Fig. 7" + tag, "CIPG-RRC success rate about 0.9 after 30 iterations", "about 0.9",
       on([](const ReportContext& ctx, const std::string& b, const std::string& v) -> std::optional<ClaimOutcome> {
         const MeanInterval succ = metric_at(pend(ctx, b, v, "cipg-rrc"), 30, &IterationMetrics::success_rate);
         return judged_after(fmt_mi(succ), task_iterations(ctx, "pendulum"), 30, about(succ.mean, 0.9));
       })},
      {"Fig. 7" + tag, "CIPG-RRC's success rate is higher than any other algorithm's",
       "highest (we require P(CIPG-RRC's run > the other's) > 0.5 against each)",
       on([](const ReportContext& ctx, const std::string& b, const std::string& v) -> std::optional<ClaimOutcome> {
         const int its = task_iterations(ctx, "pendulum");
         const int at = std::min(its, 30);
         const std::vector<double> rrc = metric_runs(pend(ctx, b, v, "cipg-rrc"), at, &IterationMetrics::success_rate);
         std::string all, improvements;
         bool highest = !rrc.empty();
         for (const char* a : {"c-pg", "rlstd-pg", "cipg-frrc"}) {
           const std::vector<double> other = metric_runs(pend(ctx, b, v, a), at, &IterationMetrics::success_rate);
           append(all, ", ", std::string(a) + " " + fmt(mean_interval(other).mean));
           append(improvements, "; ", fmt_improvement("cipg-rrc", rrc, a, other));
           highest = highest && probability_of_improvement(rrc, other) > 0.5;
         }
         return judged_after("cipg-rrc " + fmt(mean_interval(rrc).mean) + " vs " + all + "; " + improvements, its, 30,
                             highest);
       })},
      // "better" needs a margin: at least 10% more balancing steps than RLSTD-PG
      {"Fig. 6" + tag, "CIPG-FRRC and c-PG perform better than RLSTD-PG after 15 iterations",
       "better (we require at least 10% more steps)",
       on([](const ReportContext& ctx, const std::string& b, const std::string& v) -> std::optional<ClaimOutcome> {
         const int its = task_iterations(ctx, "pendulum");
         const double rl = metric_mean_over(pend(ctx, b, v, "rlstd-pg"), 15, its, &IterationMetrics::mean_steps);
         const double fr = metric_mean_over(pend(ctx, b, v, "cipg-frrc"), 15, its, &IterationMetrics::mean_steps);
         const double cp = metric_mean_over(pend(ctx, b, v, "c-pg"), 15, its, &IterationMetrics::mean_steps);
         const std::string range = its > 15 ? "iterations 15-" + std::to_string(its) : "iteration 15";
         auto runs = [&](const char* a) {
           return metric_runs_over(pend(ctx, b, v, a), 15, its, &IterationMetrics::mean_steps);
         };
         return judged_after("mean steps over " + range + ": cipg-frrc " + fmt(fr, 4) + ", c-pg " + fmt(cp, 4) +
                                 ", rlstd-pg " + fmt(rl, 4) + "; " +
                                 fmt_improvement("cipg-frrc", runs("cipg-frrc"), "rlstd-pg", runs("rlstd-pg")) + "; " +
                                 fmt_improvement("c-pg", runs("c-pg"), "rlstd-pg", runs("rlstd-pg")),
                             its, 15, fr > 1.1 * rl && cp > 1.1 * rl);
       })},
  };
}

// --- Figs. 9-10: mountain car, per backend ---------------------------------------------------------
// The mountain-car claims on `backend`; each applies when CIPG-RRC ran there.
std::vector<Claim> mountain_car_claims(const std::string& backend) {
  const std::string tag = " [" + backend + "]";
  auto on = [&](BackendCheck check) { return when_ran("mountain_car", backend, check); };
  return {
      {"Figs. 9-10" + tag, "LS-based algorithms need under 800 steps with 100% success after 3 iterations",
       "< 800 steps, success 1",
       on([](const ReportContext& ctx, const std::string& b, const std::string& v) -> std::optional<ClaimOutcome> {
         std::string ours;
         bool ok = true;
         for (const char* a : {"rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
           const std::vector<double> steps = metric_runs(car(ctx, b, v, a), 3, &IterationMetrics::mean_steps);
           const MeanInterval su = metric_at(car(ctx, b, v, a), 3, &IterationMetrics::success_rate);
           append(ours, "; ", std::string(a) + " steps " + fmt_mean_iqm(steps) + ", success " + fmt_mi(su));
           ok = ok && mean_interval(steps).mean < 800 && su.mean >= 0.99;
         }
         return judged_after(ours, task_iterations(ctx, "mountain_car"), 3, ok);
       })},
      {"Fig. 10" + tag, "CIPG-RRC and RLSTD-PG reach success 1 after 2 iterations", "1",
       on([](const ReportContext& ctx, const std::string& b, const std::string& v) -> std::optional<ClaimOutcome> {
         std::string ours;
         bool ok = true;
         for (const char* a : {"cipg-rrc", "rlstd-pg"}) {
           const MeanInterval su = metric_at(car(ctx, b, v, a), 2, &IterationMetrics::success_rate);
           append(ours, ", ", std::string(a) + " " + fmt_mi(su));
           ok = ok && su.mean >= 0.99;
         }
         return judged_after(ours, task_iterations(ctx, "mountain_car"), 2, ok);
       })},
      {"Figs. 9-10" + tag, "c-PG needs more than 7 iterations to reach about 1200 steps and 93.8% success",
       "about 1200 steps, 0.938",
       on([](const ReportContext& ctx, const std::string& b, const std::string& v) -> std::optional<ClaimOutcome> {
         const std::vector<double> steps = metric_runs(car(ctx, b, v, "c-pg"), 7, &IterationMetrics::mean_steps);
         const MeanInterval su = metric_at(car(ctx, b, v, "c-pg"), 7, &IterationMetrics::success_rate);
         const double st7 = mean_interval(steps).mean, su7 = su.mean;
         return judged_after("after 7 iterations: steps " + fmt_mean_iqm(steps) + ", success " + fmt_mi(su),
                             task_iterations(ctx, "mountain_car"), 7,
                             about(st7, 1200) && std::fabs(su7 - 0.938) <= 0.1);
       })},
  };
}

// --- Table I: training time -------------------------------------------------------------------------
// CIPG-RRC is the most expensive on `pt.env` and `backend`; applies when c-PG ran there.
Claim table1_claim(const PaperTime& pt, const std::string& backend) {
  const std::string env = pt.env;
  return {"Table I [" + backend + "]", env + ": CIPG-RRC is the most expensive and CIPG-FRRC cheaper than it",
          "CIPG-RRC / CIPG-FRRC = " + fmt(pt.t[2] / pt.t[3]),
          [env, backend](const ReportContext& ctx, const std::string& v) -> std::optional<ClaimOutcome> {
            if (!find_job(ctx, v, env, backend, "c-pg")) return std::nullopt;
            double t[4];
            for (int i = 0; i < 4; ++i) t[i] = mean_train_seconds(find_job(ctx, v, env, backend, kAlgorithms[i]));
            const bool rrc_slowest = t[2] > t[0] && t[2] > t[1] && t[2] > t[3];
            return judged(
                "CIPG-RRC / CIPG-FRRC = " + fmt(t[2] / t[3]) + "; RRC slowest: " + (rrc_slowest ? "yes" : "no"),
                rrc_slowest && t[3] < t[2]);
          }};
}

}  // namespace

std::string verdict_text(const ClaimOutcome& outcome) {
  switch (outcome.verdict) {
    case Verdict::reproduced:
      return "reproduced";
    case Verdict::not_reproduced:
      return "not reproduced";
    case Verdict::not_comparable:
      break;
  }
  return "not comparable (" + outcome.why_not_comparable + ")";
}

std::vector<Claim> paper_claims() {
  std::vector<Claim> table = {
      {"Fig. 2", "RLSTD (xi 0.2) and RC (xi 0.2) norms grow with the number of samples", "grow over 0..5000 samples",
       fig2_norms_grow, true},
      {"Fig. 2", "RRC and FRRC (xi 1e-4) norms stay flat", "almost invariant", fig2_norms_flat, true},
      {"Fig. 2", "RC, RRC and FRRC curves cross near k = 2000 (FRRC weight 2n xi, the default)", "k = 2000",
       fig2_crossing("frrc"), true},
      {"Fig. 2", "RC, RRC and FRRC curves cross near k = 2000 (FRRC weight xi, read literally)", "k = 2000",
       fig2_crossing("frrc-literal"), true},
      {"Fig. 3", "LS-based algorithms' MSE about 0.2 after 4 iterations", "about 0.2", chain_ls_mse_after_4},
      {"Fig. 3", "c-PG's MSE about 0.7 after 20 iterations", "about 0.7", chain_cpg_mse_after_20},
      {"Fig. 3", "LS-based algorithms have smaller MSE than c-PG", "smaller", chain_ls_below_cpg},
      {"Fig. 4", "CIPG-RRC near-optimal after 6 iterations",
       "near optimal (we require P(optimal action) >= 0.9 in at least 90% of states)", chain_rrc_near_optimal_after_6},
      {"Fig. 4", "CIPG-RRC's policy is the best of CIPG-RRC, RLSTD-PG and c-PG after 2 iterations",
       "best (we require P(CIPG-RRC's run > the other's) > 0.5 against each)", chain_rrc_best_after_2},
  };
  auto add = [&](std::vector<Claim> claims) {
    for (auto& c : claims) table.push_back(std::move(c));
  };
  for (auto& c : table) c.task = c.figure == "Fig. 2" ? "" : "chain";
  for (auto& c : table) c.backend = c.task.empty() ? "" : "analytic";
  auto add_on = [&](std::vector<Claim> claims, const char* task, const char* backend) {
    for (auto& c : claims) {
      c.task = task;
      c.backend = backend;
    }
    add(std::move(claims));
  };
  for (const char* backend : {"analytic", "bullet"}) add_on(pendulum_claims(backend), "pendulum", backend);
  for (const char* backend : {"analytic", "box2d"}) add_on(mountain_car_claims(backend), "mountain_car", backend);
  for (const PaperTime& pt : paper_table1())
    for (const char* backend : kBackends) add_on({table1_claim(pt, backend)}, pt.env, backend);
  return table;
}

std::vector<EvaluatedClaim> evaluate_claims(const std::vector<Claim>& table, const ReportContext& ctx) {
  std::vector<EvaluatedClaim> out;
  for (const Claim& c : table) {
    EvaluatedClaim e{&c, {}};
    bool any = false;
    for (const Reading& r : paper_readings()) {
      e.outcomes.push_back(c.check(ctx, reading_variant(r)));
      any = any || e.outcomes.back().has_value();
    }
    if (any) out.push_back(std::move(e));
  }
  return out;
}

}  // namespace cipg::report
