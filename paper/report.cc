#include "paper/report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>

#include "core/io.h"
#include "experiments/plot.h"
#include "experiments/stats.h"

namespace cipg {
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const char* kAlgorithms[] = {"c-pg", "rlstd-pg", "cipg-rrc", "cipg-frrc"};

// iterations of the main experiments on `env` (every algorithm runs the same number)
int task_iterations(const ReportContext& ctx, const std::string& env) {
  for (const auto& j : *ctx.jobs)
    if (j.variant.empty() && j.spec.env == env) return j.spec.iterations;
  return 0;
}

// --- looking results up ------------------------------------------------------------------------
const ReportJob* find_job(const ReportContext& ctx, const std::string& variant, const std::string& env,
                          const std::string& backend, const std::string& algorithm) {
  for (const auto& j : *ctx.jobs)
    if (j.variant == variant && j.spec.env == env && j.spec.backend == backend && j.spec.algorithm == algorithm)
      return &j;
  return nullptr;
}

MeanInterval metric_at(const ReportJob* job, int iteration, double IterationMetrics::*field) {
  if (!job) return mean_interval({});
  std::vector<double> v;
  for (const auto& r : job->runs)
    if (!r.diverged && iteration < static_cast<int>(r.iterations.size())) v.push_back(r.iterations[iteration].*field);
  return mean_interval(v);
}

// mean of the metric over iterations [from, to] (each iteration's mean over runs)
double metric_mean_over(const ReportJob* job, int from, int to, double IterationMetrics::*field) {
  double sum = 0;
  int n = 0;
  for (int it = from; it <= to; ++it) {
    const MeanInterval m = metric_at(job, it, field);
    if (m.n > 0) {
      sum += m.mean;
      ++n;
    }
  }
  return n ? sum / n : kNaN;
}

// mean over runs of P(optimal action | s) per state at an iteration (chain)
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
  for (const auto& v : per_state) out.push_back(mean_interval(v).mean);
  return out;
}

double mean_train_seconds(const ReportJob* job) {
  if (!job || job->runs.empty()) return kNaN;
  double s = 0;
  for (const auto& r : job->runs) s += r.train_cpu_seconds;
  return s / static_cast<double>(job->runs.size());
}

// --- formatting ---------------------------------------------------------------------------------
std::string fmt(double x, int digits = 3) {
  if (!std::isfinite(x)) return "n/a";
  std::ostringstream s;
  s.precision(digits);
  s << x;
  return s.str();
}

std::string fmt_mi(const MeanInterval& m, int digits = 3) {
  if (m.n == 0) return "n/a";
  if (m.n < 2) return fmt(m.mean, digits);
  return fmt(m.mean, digits) + " [" + fmt(m.low, digits) + ", " + fmt(m.high, digits) + "]";
}

struct Claim {
  std::string where, claim, paper, ours, verdict;
};

const char* kReproduced = "reproduced";
const char* kNotReproduced = "not reproduced";

std::string not_comparable(const std::string& why) { return "not comparable (" + why + ")"; }

// "about x" rule: within a factor 1.5 of the paper's value
bool about(double ours, double paper) { return std::isfinite(ours) && ours >= paper / 1.5 && ours <= paper * 1.5; }

// --- figures --------------------------------------------------------------------------------------
Series series_of(const ReportJob* job, double IterationMetrics::*field, const std::string& title) {
  Series s;
  s.title = title;
  if (!job) return s;
  for (int it = 0; it <= job->spec.iterations; ++it) {
    const MeanInterval m = metric_at(job, it, field);
    if (m.n == 0) continue;
    s.x.push_back(it);
    s.y.push_back(m.mean);
    s.lo.push_back(m.low);
    s.hi.push_back(m.high);
  }
  return s;
}

void add_warning(std::vector<std::string>& w, bool ok, const std::string& error) {
  if (!ok) w.push_back(error);
}

}  // namespace

std::vector<std::string> paper_algorithms() { return {std::begin(kAlgorithms), std::end(kAlgorithms)}; }

std::vector<AblationVariant> ablation_variants() {
  const std::vector<std::string> all = {"c-pg", "rlstd-pg", "cipg-rrc", "cipg-frrc"};
  return {
      {"chain-sigma3", "chain feature width sigma = 3 (default 4)", "chain", all, {}, {{"chain_sigma", "3"}}},
      {"chain-sigma5", "chain feature width sigma = 5 (default 4)", "chain", all, {}, {{"chain_sigma", "5"}}},
      {"chain-reward-left", "chain reward of the state left (default: entered)", "chain", all,
       {{"reward_timing", "left"}}, {}},
      {"chain-frrc-2n", "FRRC weight 2n xi per update (default: literal xi)", "chain", {"cipg-frrc"}, {},
       {{"critic_frrc_weight", "2n"}}},
      {"pendulum-beta-iteration", "pendulum, beta_t clock = iterations (default: samples)", "pendulum", all, {},
       {{"beta_clock", "iteration"}}},
      {"pendulum-greedy", "pendulum, greedy evaluation policy (default: stochastic)", "pendulum", all, {},
       {{"eval_greedy", "true"}}},
      {"pendulum-beta-iteration-greedy", "pendulum, beta_t clock = iterations and greedy evaluation", "pendulum", all,
       {}, {{"beta_clock", "iteration"}, {"eval_greedy", "true"}}},
      {"car-beta-iteration", "mountain car, beta_t clock = iterations (default: samples)", "mountain_car", all, {},
       {{"beta_clock", "iteration"}}},
      {"car-greedy", "mountain car, greedy evaluation policy (default: stochastic)", "mountain_car", all, {},
       {{"eval_greedy", "true"}}},
      {"car-rrc-xi1e-6", "mountain car, CIPG-RRC with xi = 1e-6 (default 1e-4): a weaker sustained ridge",
       "mountain_car", {"cipg-rrc"}, {}, {{"critic_xi", "1e-06"}}},
  };
}

std::vector<std::string> write_paper_figures(const ReportContext& ctx) {
  std::vector<std::string> warnings;
  const fs::path dir = ctx.out / "figures";
  std::string error;
  // Fig. 3: chain MSE against V*
  {
    Figure f;
    f.title = "Fig. 3: chain walk, MSE of the critic against V*";
    f.xlabel = "iteration (1000 samples each)";
    f.ylabel = "mean over states of (V - V*)^2";
    f.log_y = true;
    for (const char* a : kAlgorithms)
      f.series.push_back(series_of(find_job(ctx, "", "chain", "analytic", a), &IterationMetrics::mse_vstar, a));
    add_warning(warnings, write_figure(f, dir / "fig3", &error), error);
    f.title = "Chain walk, MSE of the critic against the value of its current policy";
    f.ylabel = "mean over states of (V - V^pi)^2";
    f.series.clear();
    for (const char* a : kAlgorithms)
      f.series.push_back(series_of(find_job(ctx, "", "chain", "analytic", a), &IterationMetrics::mse_vpi, a));
    add_warning(warnings, write_figure(f, dir / "fig3-vpi", &error), error);
  }
  // Fig. 4: P(left | s) after selected iterations
  for (const char* a : kAlgorithms) {
    const ReportJob* job = find_job(ctx, "", "chain", "analytic", a);
    if (!job) continue;
    Figure f;
    f.title = std::string("Fig. 4: chain walk, P(left | s) of ") + a;
    f.xlabel = "state";
    f.ylabel = "P(left | s)";
    f.y_range = std::make_pair(-0.02, 1.02);
    const int last = job->spec.iterations;
    std::vector<int> its;
    for (int it : {1, 2, 6, last})
      if (it >= 1 && it <= last && std::find(its.begin(), its.end(), it) == its.end()) its.push_back(it);
    for (int it : its) {
      Series s;
      s.title = "after iteration " + std::to_string(it);
      std::vector<std::vector<double>> per_state;
      for (const auto& r : job->runs) {
        if (r.diverged || it >= static_cast<int>(r.iterations.size())) continue;
        const auto& left = r.iterations[it].left_probability;
        per_state.resize(left.size());
        for (size_t st = 0; st < left.size(); ++st) per_state[st].push_back(left[st]);
      }
      for (size_t st = 0; st < per_state.size(); ++st) {
        const MeanInterval m = mean_interval(per_state[st]);
        s.x.push_back(static_cast<double>(st + 1));
        s.y.push_back(m.mean);
        s.lo.push_back(m.low);
        s.hi.push_back(m.high);
      }
      f.series.push_back(std::move(s));
    }
    Series opt;
    opt.title = "optimal policy";
    const size_t n = f.series.empty() ? 20 : f.series[0].x.size();
    for (size_t st = 0; st < n; ++st) {
      opt.x.push_back(static_cast<double>(st + 1));
      opt.y.push_back(2 * st < n ? 1.0 : 0.0);
    }
    f.series.push_back(opt);
    add_warning(warnings, write_figure(f, dir / (std::string("fig4-") + a), &error), error);
  }
  // Figs. 6-7, 9-10, for each backend present
  struct Panel {
    const char* env;
    const char* stem;
    const char* title;
    double IterationMetrics::*field;
    const char* ylabel;
  };
  const Panel panels[] = {{"pendulum", "fig6", "Fig. 6: inverted pendulum, mean balancing steps", &IterationMetrics::mean_steps, "steps"},
                          {"pendulum", "fig7", "Fig. 7: inverted pendulum, success rate", &IterationMetrics::success_rate, "success rate"},
                          {"mountain_car", "fig9", "Fig. 9: mountain car, mean steps to the goal", &IterationMetrics::mean_steps, "steps"},
                          {"mountain_car", "fig10", "Fig. 10: mountain car, success rate", &IterationMetrics::success_rate, "success rate"}};
  for (const Panel& p : panels) {
    for (const char* backend : {"analytic", "bullet", "box2d"}) {
      if (!find_job(ctx, "", p.env, backend, "c-pg")) continue;
      Figure f;
      if (p.field == &IterationMetrics::success_rate) f.y_range = std::make_pair(-0.02, 1.02);
      f.title = std::string(p.title) + " (" + backend + ")";
      f.xlabel = "iteration";
      f.ylabel = p.ylabel;
      for (const char* a : kAlgorithms) f.series.push_back(series_of(find_job(ctx, "", p.env, backend, a), p.field, a));
      const std::string stem = std::string(p.stem) + (std::string(backend) == "analytic" ? "" : std::string("-") + backend);
      add_warning(warnings, write_figure(f, dir / stem, &error), error);
    }
  }
  return warnings;
}

void write_report(const ReportContext& ctx) {
  const Fig2Result& f2 = *ctx.fig2;
  std::vector<Claim> claims;

  // ---- Fig. 2 ----
  auto norm_at = [&](const std::string& critic, int k) {
    const NormCurve& c = f2.curve(critic);
    for (size_t i = 0; i < f2.sample_counts.size(); ++i)
      if (f2.sample_counts[i] >= k) return c.theta_norm[i].mean;
    return c.theta_norm.back().mean;
  };
  const int k_end = ctx.fig2_params.samples;
  const int k_early = std::max(ctx.fig2_params.record_every, k_end / 10);
  const int k_mid = std::max(ctx.fig2_params.record_every, k_end / 5);
  {
    const double rl = norm_at("rlstd", k_end) / norm_at("rlstd", k_early);
    const double rc = norm_at("rc", k_end) / norm_at("rc", k_early);
    claims.push_back({"Fig. 2", "RLSTD (xi 0.2) and RC (xi 0.2) norms grow with the number of samples",
                      "grow over 0..5000 samples",
                      "theta norm ratio " + std::to_string(k_end) + "/" + std::to_string(k_early) + " samples: RLSTD " +
                          fmt(rl) + ", RC " + fmt(rc),
                      (rl > 1.02 && rc > 1.02) ? kReproduced : kNotReproduced});
    std::string ours;
    bool flat = true;
    for (const char* c : {"rrc", "frrc", "frrc-2n"}) {
      const double change = norm_at(c, k_end) / norm_at(c, k_mid) - 1;
      ours += std::string(ours.empty() ? "" : ", ") + c + " " + fmt(100 * change, 2) + "%";
      flat = flat && std::fabs(change) < 0.15;
    }
    claims.push_back({"Fig. 2", "RRC and FRRC (xi 1e-4) norms stay flat", "almost invariant",
                      "change from " + std::to_string(k_mid) + " to " + std::to_string(k_end) + " samples: " + ours,
                      flat ? kReproduced : kNotReproduced});
    auto crossing = [&](const std::string& a, const std::string& b) {
      for (const auto& c : f2.crossings)
        if (c.a == a && c.b == b) return c.sample;
      return -1.0;
    };
    for (const char* frrc : {"frrc", "frrc-2n"}) {
      const double x1 = crossing("rc", "rrc"), x2 = crossing("rc", frrc);
      const bool near = x1 >= 1500 && x1 <= 2500 && x2 >= 1500 && x2 <= 2500;
      claims.push_back({"Fig. 2",
                        std::string("RC, RRC and FRRC curves cross near k = 2000 (FRRC weight ") +
                            (std::string(frrc) == "frrc" ? "xi, literal" : "2n xi") + ")",
                        "k = 2000",
                        "RC x RRC at " + (x1 < 0 ? std::string("none") : fmt(x1, 4)) + ", RC x " + frrc + " at " +
                            (x2 < 0 ? std::string("none") : fmt(x2, 4)),
                        k_end < 2500 ? not_comparable("profile stops at " + std::to_string(k_end) + " samples")
                                     : (near ? kReproduced : kNotReproduced)});
    }
  }

  // ---- Fig. 3 / 4 (chain) ----
  auto chain = [&](const char* a) { return find_job(ctx, "", "chain", "analytic", a); };
  const int chain_its = task_iterations(ctx, "chain");
  {
    std::string ours;
    bool ok = true;
    for (const char* a : {"rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
      const MeanInterval m = metric_at(chain(a), 4, &IterationMetrics::mse_vstar);
      ours += std::string(ours.empty() ? "" : "; ") + a + " " + fmt_mi(m);
      ok = ok && about(m.mean, 0.2);
    }
    claims.push_back({"Fig. 3", "LS-based algorithms' MSE about 0.2 after 4 iterations", "about 0.2", ours,
                      chain_its < 4 ? not_comparable("profile has " + std::to_string(chain_its) + " iterations")
                                    : (ok ? kReproduced : kNotReproduced)});
    const MeanInterval cpg = metric_at(chain("c-pg"), 20, &IterationMetrics::mse_vstar);
    claims.push_back({"Fig. 3", "c-PG's MSE about 0.7 after 20 iterations", "about 0.7", "c-pg " + fmt_mi(cpg),
                      chain_its < 20 ? not_comparable("profile has " + std::to_string(chain_its) + " iterations")
                                     : (about(cpg.mean, 0.7) ? kReproduced : kNotReproduced)});
    std::string ls_vs;
    bool smaller = true;
    const double cpg_end = metric_at(chain("c-pg"), chain_its, &IterationMetrics::mse_vstar).mean;
    for (const char* a : {"rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
      const double v = metric_at(chain(a), chain_its, &IterationMetrics::mse_vstar).mean;
      ls_vs += std::string(ls_vs.empty() ? "" : ", ") + a + " " + fmt(v);
      smaller = smaller && v < cpg_end;
    }
    claims.push_back({"Fig. 3", "LS-based algorithms have smaller MSE than c-PG", "smaller",
                      "after iteration " + std::to_string(chain_its) + ": " + ls_vs + " vs c-pg " + fmt(cpg_end),
                      smaller ? kReproduced : kNotReproduced});
    const auto p6 = optimal_action_probability(chain("cipg-rrc"), 6);
    int good = 0;
    double worst = 1;
    for (double p : p6) {
      good += p >= 0.9 ? 1 : 0;
      worst = std::min(worst, p);
    }
    claims.push_back({"Fig. 4", "CIPG-RRC near-optimal after 6 iterations",
                      "near optimal (we require P(optimal action) >= 0.9 in at least 90% of states)",
                      p6.empty() ? "n/a"
                                 : std::to_string(good) + " of " + std::to_string(p6.size()) +
                                       " states have P(optimal) >= 0.9; lowest " + fmt(worst),
                      chain_its < 6 ? not_comparable("profile has " + std::to_string(chain_its) + " iterations")
                                    : (good * 10 >= 9 * static_cast<int>(p6.size()) ? kReproduced : kNotReproduced)});
    std::string best;
    double rrc_mean = kNaN, other_max = -1;
    for (const char* a : {"cipg-rrc", "rlstd-pg", "c-pg"}) {
      const auto p2 = optimal_action_probability(chain(a), 2);
      double m = 0;
      for (double p : p2) m += p;
      m = p2.empty() ? kNaN : m / static_cast<double>(p2.size());
      best += std::string(best.empty() ? "" : ", ") + a + " " + fmt(m);
      if (std::string(a) == "cipg-rrc") rrc_mean = m;
      else other_max = std::max(other_max, m);
    }
    claims.push_back({"Fig. 4", "CIPG-RRC's policy is the best of CIPG-RRC, RLSTD-PG and c-PG after 2 iterations",
                      "best", "mean over states of P(optimal action): " + best,
                      chain_its < 2 ? not_comparable("profile has " + std::to_string(chain_its) + " iterations")
                                    : (rrc_mean >= other_max ? kReproduced : kNotReproduced)});
  }

  // ---- Figs. 6-7, 9-10, per backend ----
  for (const char* backend : {"analytic", "bullet"}) {
    auto pend = [&](const char* a) { return find_job(ctx, "", "pendulum", backend, a); };
    if (!pend("cipg-rrc")) continue;
    const std::string tag = std::string(" [") + backend + "]";
    const int its = task_iterations(ctx, "pendulum");
    const MeanInterval steps = metric_at(pend("cipg-rrc"), 30, &IterationMetrics::mean_steps);
    const MeanInterval succ = metric_at(pend("cipg-rrc"), 30, &IterationMetrics::success_rate);
    const std::string short_profile = "profile has " + std::to_string(its) + " iterations";
    claims.push_back({"Fig. 6" + tag, "CIPG-RRC balances about 2800 steps on average after 30 iterations", "about 2800",
                      fmt_mi(steps, 4), its < 30 ? not_comparable(short_profile) : (about(steps.mean, 2800) ? kReproduced : kNotReproduced)});
    claims.push_back({"Fig. 7" + tag, "CIPG-RRC success rate about 0.9 after 30 iterations", "about 0.9", fmt_mi(succ),
                      its < 30 ? not_comparable(short_profile) : (about(succ.mean, 0.9) ? kReproduced : kNotReproduced)});
    double others = -1;
    std::string all;
    for (const char* a : {"c-pg", "rlstd-pg", "cipg-frrc"}) {
      const double v = metric_at(pend(a), std::min(its, 30), &IterationMetrics::success_rate).mean;
      others = std::max(others, v);
      all += std::string(all.empty() ? "" : ", ") + a + " " + fmt(v);
    }
    const double rrc_s = metric_at(pend("cipg-rrc"), std::min(its, 30), &IterationMetrics::success_rate).mean;
    claims.push_back({"Fig. 7" + tag, "CIPG-RRC's success rate is higher than any other algorithm's", "highest",
                      "cipg-rrc " + fmt(rrc_s) + " vs " + all,
                      its < 30 ? not_comparable(short_profile) : (rrc_s > others ? kReproduced : kNotReproduced)});
    const double rl = metric_mean_over(pend("rlstd-pg"), 15, its, &IterationMetrics::mean_steps);
    const double fr = metric_mean_over(pend("cipg-frrc"), 15, its, &IterationMetrics::mean_steps);
    const double cp = metric_mean_over(pend("c-pg"), 15, its, &IterationMetrics::mean_steps);
    // "better" needs a margin: at least 10% more balancing steps than RLSTD-PG
    claims.push_back({"Fig. 6" + tag, "CIPG-FRRC and c-PG perform better than RLSTD-PG after 15 iterations",
                      "better (we require at least 10% more steps)",
                      "mean steps over iterations 15-" + std::to_string(its) + ": cipg-frrc " + fmt(fr, 4) + ", c-pg " +
                          fmt(cp, 4) + ", rlstd-pg " + fmt(rl, 4),
                      its < 15 ? not_comparable(short_profile)
                               : ((fr > 1.1 * rl && cp > 1.1 * rl) ? kReproduced : kNotReproduced)});
  }
  for (const char* backend : {"analytic", "box2d"}) {
    auto car = [&](const char* a) { return find_job(ctx, "", "mountain_car", backend, a); };
    if (!car("cipg-rrc")) continue;
    const std::string tag = std::string(" [") + backend + "]";
    const int its = task_iterations(ctx, "mountain_car");
    const std::string short_profile = "profile has " + std::to_string(its) + " iterations";
    std::string ours;
    bool ok = true;
    for (const char* a : {"rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
      const double st = metric_at(car(a), 3, &IterationMetrics::mean_steps).mean;
      const double su = metric_at(car(a), 3, &IterationMetrics::success_rate).mean;
      ours += std::string(ours.empty() ? "" : "; ") + a + " " + fmt(st, 4) + " steps, " + fmt(su) + " success";
      ok = ok && st < 800 && su >= 0.99;
    }
    claims.push_back({"Figs. 9-10" + tag, "LS-based algorithms need under 800 steps with 100% success after 3 iterations",
                      "< 800 steps, success 1", ours, its < 3 ? not_comparable(short_profile) : (ok ? kReproduced : kNotReproduced)});
    ours.clear();
    ok = true;
    for (const char* a : {"cipg-rrc", "rlstd-pg"}) {
      const double su = metric_at(car(a), 2, &IterationMetrics::success_rate).mean;
      ours += std::string(ours.empty() ? "" : ", ") + a + " " + fmt(su);
      ok = ok && su >= 0.99;
    }
    claims.push_back({"Fig. 10" + tag, "CIPG-RRC and RLSTD-PG reach success 1 after 2 iterations", "1", ours,
                      its < 2 ? not_comparable(short_profile) : (ok ? kReproduced : kNotReproduced)});
    const double st7 = metric_at(car("c-pg"), 7, &IterationMetrics::mean_steps).mean;
    const double su7 = metric_at(car("c-pg"), 7, &IterationMetrics::success_rate).mean;
    claims.push_back({"Figs. 9-10" + tag, "c-PG needs more than 7 iterations to reach about 1200 steps and 93.8% success",
                      "about 1200 steps, 0.938", "after 7 iterations: " + fmt(st7, 4) + " steps, " + fmt(su7) + " success",
                      its < 7 ? not_comparable(short_profile)
                              : ((about(st7, 1200) && std::fabs(su7 - 0.938) <= 0.1) ? kReproduced : kNotReproduced)});
  }

  // ---- Table I ----
  struct PaperTime {
    const char* env;
    double t[4];  // c-pg, rlstd-pg, cipg-rrc, cipg-frrc; NaN = unreadable
  };
  const PaperTime paper_times[] = {{"chain", {kNaN, kNaN, 5.27, 3.68}},
                                   {"pendulum", {30.39, 40.34, 127.08, 47.89}},
                                   {"mountain_car", {4.29, 5.16, 10.67, 6.53}}};
  std::ostringstream table1, table1_csv;
  table1_csv << "env,backend,algorithm,train_cpu_seconds_per_run_mean,paper_seconds,ratio_to_cipg_frrc,paper_ratio_to_cipg_frrc\n";
  table1 << "| problem | backend | c-PG | RLSTD-PG | CIPG-RRC | CIPG-FRRC | CIPG-RRC / CIPG-FRRC (paper) |\n|---|---|---|---|---|---|---|\n";
  for (const PaperTime& pt : paper_times) {
    for (const char* backend : {"analytic", "bullet", "box2d"}) {
      if (!find_job(ctx, "", pt.env, backend, "c-pg")) continue;
      double t[4];
      for (int i = 0; i < 4; ++i) t[i] = mean_train_seconds(find_job(ctx, "", pt.env, backend, kAlgorithms[i]));
      table1 << "| " << pt.env << " | " << backend;
      for (int i = 0; i < 4; ++i)
        table1 << " | " << fmt(t[i]) << " s (paper " << (std::isfinite(pt.t[i]) ? fmt(pt.t[i], 4) + " s" : "unreadable")
               << ")";
      table1 << " | " << fmt(t[2] / t[3]) << " (" << fmt(pt.t[2] / pt.t[3]) << ") |\n";
      for (int i = 0; i < 4; ++i)
        table1_csv << pt.env << ',' << backend << ',' << kAlgorithms[i] << ',' << format_double(t[i]) << ','
                   << (std::isfinite(pt.t[i]) ? format_double(pt.t[i]) : "") << ',' << format_double(t[i] / t[3]) << ','
                   << (std::isfinite(pt.t[i]) ? format_double(pt.t[i] / pt.t[3]) : "") << '\n';
      const bool rrc_slowest = t[2] > t[0] && t[2] > t[1] && t[2] > t[3];
      claims.push_back({std::string("Table I [") + backend + "]",
                        std::string(pt.env) + ": CIPG-RRC is the most expensive and CIPG-FRRC cheaper than it",
                        "CIPG-RRC / CIPG-FRRC = " + fmt(pt.t[2] / pt.t[3]),
                        "CIPG-RRC / CIPG-FRRC = " + fmt(t[2] / t[3]) + "; RRC slowest: " + (rrc_slowest ? "yes" : "no"),
                        rrc_slowest && t[3] < t[2] ? kReproduced : kNotReproduced});
    }
  }
  write_file_atomic(ctx.out / "table1.csv", table1_csv.str());

  // ---- the document ----
  std::ostringstream md;
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&now));
  std::string cpu = "unknown CPU";
  {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("model name", 0) == 0) {
        cpu = line.substr(line.find(':') + 2);
        break;
      }
  }
  int reproduced = 0, not_repro = 0, not_comp = 0;
  for (const auto& c : claims) {
    if (c.verdict == kReproduced) ++reproduced;
    else if (c.verdict == kNotReproduced) ++not_repro;
    else ++not_comp;
  }
  md << "# Reproduction report: CIPG with RRC/FRRC critics (Li & Li, TNNLS)\n\n";
  std::string its_text, samples, ids;
  for (const auto& id : paper_task_ids()) {
    const Task& task = find_task(id);
    ids += (ids.empty() ? "" : "/") + id;
    its_text += (its_text.empty() ? "" : "/") + std::to_string(ctx.profile.task_iterations(task));
    samples += (samples.empty() ? "" : "/") + std::to_string(ctx.profile.task_samples(task));
  }
  md << "- command: `" << ctx.command_line << "`\n";
  md << "- profile: **" << ctx.profile.name << "** (" << ctx.profile.runs << " runs, " << ctx.profile.eval_episodes
     << " evaluation episodes, iterations " << ids << " " << its_text << ", samples per iteration " << samples
     << "); backend: " << ctx.backend << "; master seed " << ctx.seed << "\n";
  md << "- machine: " << cpu << ", " << sysconf(_SC_NPROCESSORS_ONLN) << " logical CPUs; finished " << date << "\n";
  md << "- wall time " << fmt(ctx.wall_seconds, 4) << " s; " << ctx.computed << " runs computed, " << ctx.reused
     << " reused from an earlier interrupted invocation\n\n";
  md << "## Verdicts\n\n" << reproduced << " reproduced, " << not_repro << " not reproduced, " << not_comp
     << " not comparable. Rules: \"about x\" means within a factor 1.5 of x; values are means over runs with 95% "
        "Student-t intervals in brackets; diverged runs are excluded and listed below.\n\n";
  md << "| figure | paper's claim | paper | ours | verdict |\n|---|---|---|---|---|\n";
  for (const auto& c : claims)
    md << "| " << c.where << " | " << c.claim << " | " << c.paper << " | " << c.ours << " | " << c.verdict << " |\n";
  md << "\n## Table I: training time per run\n\nCPU seconds of training (sampling, critic and actor updates; "
        "evaluation excluded) per run, mean over runs, on this machine; the paper's seconds were measured on its "
        "machine, so only the ratios compare.\n\n"
     << table1.str() << "\n";
  md << "## Cost of each experiment\n\nCPU seconds summed over runs (training, evaluation); with T worker threads "
        "the wall time is about their sum divided by T.\n\n| experiment | runs | training CPU s | evaluation CPU s |\n"
        "|---|---|---|---|\n";
  for (const auto& j : *ctx.jobs) {
    double train = 0, eval = 0;
    for (const auto& r : j.runs) {
      train += r.train_cpu_seconds;
      eval += r.eval_cpu_seconds;
    }
    md << "| " << (j.variant.empty() ? "" : j.variant + "/") << j.spec.name() << " | " << j.runs.size() << " | "
       << fmt(train, 4) << " | " << fmt(eval, 4) << " |\n";
  }
  md << "\n## Figures\n\n";
  md << "![Fig. 2](fig2/fig2.png)\n\n![Fig. 3](figures/fig3.png)\n\n![Fig. 4](figures/fig4-cipg-rrc.png)\n\n";
  for (const char* stem : {"fig6", "fig7", "fig9", "fig10"}) md << "![" << stem << "](figures/" << stem << ".png)\n\n";
  if (ctx.backend == "physics")
    for (const char* stem : {"fig6-bullet", "fig7-bullet", "fig9-box2d", "fig10-box2d"})
      md << "![" << stem << "](figures/" << stem << ".png)\n\n";
  if (!ctx.videos.empty()) {
    md << "Videos of final policies (one evaluation episode each, run 0):\n\n";
    for (const auto& [title, path] : ctx.videos) md << "- [" << title << "](" << path << ")\n";
    md << "\n";
  }
  md << "Every figure is also an SVG, with its data (.dat) and gnuplot script (.gp) beside it. Per-run raw results "
        "are in each experiment folder (raw.csv, runs.csv, summary.csv, runs/*.json, policies/*.json).\n\n";
  md << "## Fig. 2 numbers\n\n| critic | xi | theta norm at " << k_early << " | at " << k_mid << " | at " << k_end
     << " |\n|---|---|---|---|---|\n";
  for (const auto& c : f2.curves)
    md << "| " << c.critic << " | " << fmt(c.xi) << " | " << fmt(norm_at(c.critic, k_early)) << " | "
       << fmt(norm_at(c.critic, k_mid)) << " | " << fmt(norm_at(c.critic, k_end)) << " |\n";
  md << "\nCrossings of the mean curves: ";
  for (const auto& c : f2.crossings)
    md << c.a << " x " << c.b << " at " << (c.sample < 0 ? std::string("none") : fmt(c.sample, 4)) << "; ";
  md << "\n\n";

  md << "## OPEN choices used (SPEC.md)\n\n"
        "| choice | value here |\n|---|---|\n"
        "| chain reward timing | entered (r_{t+1} = r(s_{t+1})) |\n"
        "| chain feature width sigma | 4 |\n"
        "| FRRC weight per update | literal xi (Fig. 2 also shows 2n xi) |\n"
        "| psi policy | the actor's current u |\n"
        "| actor step-size clock (eq. 30 garbled) | t = global sample count |\n"
        "| evaluation policy | stochastic Gibbs policy |\n"
        "| mountain-car gamma | 0.99 |\n"
        "| Fig. 2 policy | uniform random |\n"
        "| TD(0) step size | alpha0 0.1, alpha_c 1000 |\n\n";

  if (ctx.profile.ablations) {
    md << "## Ablations of the OPEN choices\n\nEach row reruns experiments with one choice changed ("
       << ctx.profile.ablation_runs << " runs, " << ctx.profile.ablation_episodes
       << " evaluation episodes); the baseline rows are the main experiments above.\n\n";
    md << "### Chain walk\n\n| variant | algorithm | MSE vs V* after 4 | after " << chain_its
       << " | states with P(optimal) >= 0.9 after 6 | after " << chain_its << " |\n|---|---|---|---|---|---|\n";
    auto chain_row = [&](const std::string& title, const ReportJob* job) {
      if (!job) return;
      auto count = [&](int it) {
        const auto p = optimal_action_probability(job, it);
        int g = 0;
        for (double v : p) g += v >= 0.9 ? 1 : 0;
        return p.empty() ? std::string("n/a") : std::to_string(g) + "/" + std::to_string(p.size());
      };
      md << "| " << title << " | " << job->spec.algorithm << " | " << fmt(metric_at(job, 4, &IterationMetrics::mse_vstar).mean)
         << " | " << fmt(metric_at(job, chain_its, &IterationMetrics::mse_vstar).mean) << " | " << count(6) << " | "
         << count(chain_its) << " |\n";
    };
    for (const char* a : kAlgorithms) chain_row("baseline (sigma 4, entered, literal)", chain(a));
    for (const auto& v : ablation_variants())
      if (v.env == "chain")
        for (const auto& a : v.algorithms) chain_row(v.title, find_job(ctx, v.id, "chain", "analytic", a));
    for (const char* env : {"pendulum", "mountain_car"}) {
      const int its = task_iterations(ctx, env);
      md << "\n### " << (std::string(env) == "pendulum" ? "Inverted pendulum" : "Mountain car")
         << "\n\n| variant | algorithm | mean steps after " << its << " | success after " << its
         << " |\n|---|---|---|---|\n";
      auto row = [&](const std::string& title, const ReportJob* job) {
        if (!job) return;
        md << "| " << title << " | " << job->spec.algorithm << " | "
           << fmt_mi(metric_at(job, its, &IterationMetrics::mean_steps), 4) << " | "
           << fmt_mi(metric_at(job, its, &IterationMetrics::success_rate)) << " |\n";
      };
      for (const char* a : kAlgorithms) row("baseline", find_job(ctx, "", env, "analytic", a));
      for (const auto& v : ablation_variants())
        if (v.env == env)
          for (const auto& a : v.algorithms) row(v.title, find_job(ctx, v.id, env, "analytic", a));
    }
    md << "\n";
  }

  md << "## Diverged runs\n\n";
  int total_diverged = 0;
  for (const auto& j : *ctx.jobs)
    for (const auto& r : j.runs)
      if (r.diverged) {
        if (total_diverged++ == 0) md << "| experiment | run | seed | what |\n|---|---|---|---|\n";
        md << "| " << (j.variant.empty() ? "" : j.variant + "/") << j.spec.name() << " | " << r.run << " | " << r.seed
           << " | " << r.fault_text << " |\n";
      }
  if (total_diverged == 0) md << "None: every run of every experiment finished without a numerical fault.\n";
  else md << "\nThese runs are excluded from every aggregate above (each summary.csv gives runs_used and runs_excluded).\n";
  if (!ctx.warnings.empty()) {
    md << "\n## Warnings\n\n";
    for (const auto& w : ctx.warnings) md << "- " << w << '\n';
  }
  write_file_atomic(ctx.out / "REPORT.md", md.str());
}

}  // namespace cipg
