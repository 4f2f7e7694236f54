// REPORT.md and table1.csv: the evaluated claim table (paper/claims.h) and, around it, Table I as
// measured here, the cost of each experiment, the figures, Fig. 2's numbers, the OPEN choices,
// the ablations, every diverged run and the warnings.
#include "paper/report.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <map>
#include <sstream>

#include "core/io.h"
#include "core/version.h"
#include "paper/ablations.h"
#include "paper/claims.h"
#include "paper/counts.h"
#include "paper/numbers.h"
#include "paper/profiles.h"
#include "paper/readings.h"
#include "paper/report_data.h"
#include "paper/sensitivity.h"

namespace cipg {
namespace {

// `text` as a Markdown code span that holds it verbatim (the command line names the user's paths):
// fenced by one backtick more than its longest run of backticks (CommonMark), so a backtick in it
// cannot end the span and nothing after it is read as Markdown or HTML; a control character (a
// newline would end the list item) is shown as \n, \t or \xNN.
std::string markdown_code(const std::string& text) {
  std::string body;
  size_t run = 0, longest = 0;
  for (const char c : text) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') body += "\\n";
    else if (c == '\t') body += "\\t";
    else if (u < 0x20 || u == 0x7f) {
      char esc[8];
      std::snprintf(esc, sizeof esc, "\\x%02x", static_cast<unsigned>(u));
      body += esc;
    } else {
      body += c;
    }
  }
  const std::string fence(longest + 1, '`');
  return longest == 0 ? fence + body + fence : fence + " " + body + " " + fence;
}
using namespace report;

// "variant/name" of an experiment
std::string experiment_name(const ReportJob& j) { return (j.variant.empty() ? "" : j.variant + "/") + j.spec.name(); }

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// Table I as measured here: the markdown table and table1.csv
struct Table1 {
  std::string markdown, csv;
};

Table1 measured_table1(const ReportContext& ctx) {
  std::ostringstream md, csv;
  csv << "env,backend,algorithm,train_cpu_seconds_per_run_mean,paper_seconds,ratio_to_cipg_frrc,paper_ratio_to_cipg_"
         "frrc\n";
  md << "| problem | backend | c-PG | RLSTD-PG | CIPG-RRC | CIPG-FRRC | CIPG-RRC / CIPG-FRRC (paper) "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const PaperTime& pt : paper_table1()) {
    for (const char* backend : kBackends) {
      if (!find_job(ctx, "", pt.env, backend, "c-pg")) continue;
      double t[4];
      for (int i = 0; i < 4; ++i) t[i] = mean_train_seconds(find_job(ctx, "", pt.env, backend, kAlgorithms[i]));
      md << "| " << pt.env << " | " << backend;
      for (int i = 0; i < 4; ++i)
        md << " | " << fmt(t[i]) << " s (paper " << (std::isfinite(pt.t[i]) ? fmt(pt.t[i], 4) + " s" : "unreadable")
           << ")";
      md << " | " << fmt(t[2] / t[3]) << " (" << fmt(pt.t[2] / pt.t[3]) << ") |\n";
      for (int i = 0; i < 4; ++i)
        csv << pt.env << ',' << backend << ',' << kAlgorithms[i] << ',' << format_double(t[i]) << ','
            << (std::isfinite(pt.t[i]) ? format_double(pt.t[i]) : "") << ',' << format_double(t[i] / t[3]) << ','
            << (std::isfinite(pt.t[i]) ? format_double(pt.t[i] / pt.t[3]) : "") << '\n';
    }
  }
  return {md.str(), csv.str()};
}

void write_header(std::ostream& md, const ReportContext& ctx) {
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S %Z", std::localtime(&now));
  md << "# Reproduction report: CIPG with RRC/FRRC critics (Li & Li, TNNLS)\n\n";
  std::string its_text, samples, ids;
  for (const auto& id : paper_task_ids()) {
    const Task& task = find_task(id);
    ids += (ids.empty() ? "" : "/") + id;
    its_text += (its_text.empty() ? "" : "/") + std::to_string(ctx.profile.task_iterations(task));
    samples += (samples.empty() ? "" : "/") + std::to_string(ctx.profile.task_samples(task));
  }
  md << "- cipg " << version() << ", commit " << git_commit() << "\n";
  md << "- command: " << markdown_code(ctx.command_line) << "\n";
  md << "- profile: **" << ctx.profile.name << "** (" << ctx.profile.runs << " runs, " << ctx.profile.eval_episodes
     << " evaluation episodes, iterations " << ids << " " << its_text << ", samples per iteration " << samples
     << "); backend: " << ctx.backend << "; master seed " << ctx.seed << "\n";
  md << "- machine: " << cpu_model() << ", " << sysconf(_SC_NPROCESSORS_ONLN) << " logical CPUs; finished " << date
     << "\n";
  md << "- wall time " << fmt(ctx.wall_seconds, 4) << " s; " << ctx.computed << " runs computed, " << ctx.reused
     << " reused from an earlier interrupted invocation\n\n";
}

std::string counts_text(const VerdictCounts& c) {
  return std::to_string(c.reproduced) + " / " + std::to_string(c.inconclusive) + " / " +
         std::to_string(c.not_reproduced) + " of " + std::to_string(c.comparable()) +
         (c.not_comparable ? " (" + std::to_string(c.not_comparable) + " not comparable)" : "");
}

// The quantiles of the resampled counts: "median [5%, 95%]"
std::string resampled_text(std::vector<int> counts) {
  if (counts.empty()) return "n/a";
  std::sort(counts.begin(), counts.end());
  auto at = [&](double q) { return counts[static_cast<size_t>(q * static_cast<double>(counts.size() - 1) + 0.5)]; };
  return std::to_string(at(0.5)) + " [" + std::to_string(at(0.05)) + ", " + std::to_string(at(0.95)) + "]";
}

// the verdicts of every part of an outcome as numbers.md entries
void record_outcome(GeneratedNumbers& numbers, const std::string& key, const std::string& what,
                    const std::optional<ClaimOutcome>& o) {
  if (!o) return;
  numbers.add(key, verdict_text(*o), what + ": verdict");
  for (const ClaimPart& p : o->parts) {
    numbers.add(key + "." + key_of(p.label), fmt_mi(p.value, 4), what + ": " + p.label);
    numbers.add(key + "." + key_of(p.label) + ".mean", fmt(p.value.mean, 4), what + ": " + p.label + " (mean)");
  }
}

void write_verdicts(std::ostream& md, const std::vector<Claim>& table, const std::vector<EvaluatedClaim>& claims,
                    const ReportContext& ctx, GeneratedNumbers& numbers) {
  const auto& readings = paper_readings();
  const ReadingCounts counts = count_readings(claims);
  md << "## Verdicts\n\n"
        "The paper leaves choices unstated or garbled that decide its results (docs/reading.md): the clock of the "
        "actor's step size beta_t (Alg. 1 lines 6 and 10 count it by sample; eq. 30 is garbled; counting iterations, "
        "or samples since the iteration began, also meets eq. 10) and whether the learned policy is evaluated "
        "greedily. The main experiments run under each reading below with the same protocol and seeds, and every "
        "claim is judged under each.\n\n"
        "**Rule.** Each claim names a statistic of our runs and the region of its values that supports the claim "
        "(the region column of the tables below, the same data that decides). The statistic's 95% interval inside "
        "the region: **reproduced**; no value in common with it: **not reproduced**; straddling its edge: "
        "**inconclusive**. \"About x\" is the region [x / 1.5, 1.5 x]. Means over runs carry studentized bootstrap "
        "intervals; comparisons of two algorithms are paired differences over the runs that share a seed "
        "(docs/statistics.md has both and their coverage at 5, 10 and 20 runs). A claim of several statistics is "
        "reproduced when all are, not reproduced when any is not. Claims whose profile ran too few iterations are "
        "not comparable and count in no denominator. Diverged runs are excluded and listed below.\n\n"
        "| reading | settings | learning-curve claims reproduced / inconclusive / not reproduced (run under every "
        "reading) | over every claim it ran |\n|---|---|---|---|\n";
  for (size_t r = 0; r < readings.size(); ++r) {
    md << "| " << readings[r].id << " | " << readings[r].settings << " | " << counts_text(counts.common[r]) << " | "
       << counts_text(counts.all[r]) << (readings[r].physics || ctx.backend != "physics" ? "" : " (analytic only)")
       << " |\n";
    const std::string key = "count." + readings[r].id;
    numbers.add(key + ".reproduced", std::to_string(counts.common[r].reproduced),
                readings[r].id + ": learning-curve claims reproduced");
    numbers.add(key + ".inconclusive", std::to_string(counts.common[r].inconclusive),
                readings[r].id + ": learning-curve claims inconclusive");
    numbers.add(key + ".not-reproduced", std::to_string(counts.common[r].not_reproduced),
                readings[r].id + ": learning-curve claims not reproduced");
    numbers.add(key + ".comparable", std::to_string(counts.common[r].comparable()),
                readings[r].id + ": learning-curve claims with a verdict (the denominator)");
  }
  md << "\n";
  std::string most;
  for (size_t r : counts.most) most += (most.empty() ? "" : ", ") + readings[r].id;
  if (counts.most.size() == 1)
    md << "The reading that reproduces the most learning-curve claims is **" << most << "**.";
  else
    md << "No single reading reproduces the most learning-curve claims: **" << most << "** tie with "
       << counts.common[counts.most.front()].reproduced << " each.";
  numbers.add("count.most", most, "the reading(s) with the most reproduced learning-curve claims");
  // the checks and the diagnostics are judged once, on the as-written experiments
  VerdictCounts checks;
  for (const auto& e : claims)
    if (e.claim->kind == ClaimKind::check && e.outcomes[0]) checks.add(e.outcomes[0]->verdict);
  md << " Apart from them, the reading-independent checks (Fig. 2's norms and crossing, Table I's costs; they "
        "follow from the regularisation algebra and the O(n^3) against O(n^2) updates, so they can hardly fail): "
     << counts_text(checks) << " reproduced / inconclusive / not reproduced.\n\n";
  numbers.add("checks.counts", counts_text(checks), "checks: reproduced / inconclusive / not reproduced of comparable");

  // uncertainty of the counts
  const int resamples = ctx.profile.count_resamples;
  if (resamples > 0) {
    const CountUncertainty u = resample_counts(ctx, table, claims, resamples, ctx.seed, ctx.threads);
    md << "### Uncertainty of the counts\n\nThe counts are themselves estimates from " << ctx.profile.runs
       << " runs. On " << resamples
       << " bootstrap resamples of the runs (drawn with replacement, the same run indices for every experiment, so "
          "runs that share a seed stay paired), every learning-curve claim is judged again by the same rules:\n\n"
          "| reading | reproduced on the runs | on the resamples: median [5%, 95%] |\n|---|---|---|\n";
    for (size_t r = 0; r < readings.size(); ++r) {
      md << "| " << readings[r].id << " | " << counts.common[r].reproduced << " | " << resampled_text(u.reproduced[r])
         << " |\n";
      numbers.add("count." + readings[r].id + ".reproduced.resampled", resampled_text(u.reproduced[r]),
                  readings[r].id + ": reproduced on the bootstrap resamples, median [5%, 95%]");
    }
    md << "\n";
    if (u.flips.empty()) {
      md << "No claim's verdict changes on more than 10% of the resamples.\n\n";
    } else {
      md << "Claims whose verdict differs from the one on the runs themselves on more than 10% of the resamples "
            "(they may flip under another master seed):\n\n| claim | reading | verdict on the runs | resamples "
            "reproduced / inconclusive / not reproduced |\n|---|---|---|---|\n";
      for (const auto& f : u.flips) {
        md << "| " << f.claim->figure << ": " << f.claim->claim << " | " << readings[f.reading].id << " | "
           << verdict_name(f.observed) << " | " << fmt(f.fraction[0], 2) << " / " << fmt(f.fraction[1], 2) << " / "
           << fmt(f.fraction[2], 2) << " |\n";
        numbers.add("flip." + f.claim->id + "." + readings[f.reading].id,
                    fmt(f.fraction[0], 2) + " / " + fmt(f.fraction[1], 2) + " / " + fmt(f.fraction[2], 2),
                    f.claim->id + " under " + readings[f.reading].id +
                        ": share of resamples reproduced / inconclusive / not reproduced");
      }
      md << "\n";
    }
  }

  // the verdict of every learning-curve claim under every reading
  md << "### Learning-curve claims\n\n| figure | paper's claim | paper | region (decides)";
  for (const Reading& r : readings) md << " | " << r.id;
  md << " | reproduced under |\n|---|---|---|---";
  for (size_t i = 0; i <= readings.size(); ++i) md << "|---";
  md << "|\n";
  for (const auto& e : claims) {
    if (e.claim->kind != ClaimKind::learning_curve) continue;
    md << "| " << e.claim->figure << " | " << e.claim->claim << " | " << e.claim->paper << " | "
       << regions_text(*e.claim);
    std::string under;
    for (size_t r = 0; r < readings.size(); ++r) {
      const auto& o = e.outcomes[r];
      md << " | " << (o ? verdict_text(*o) : std::string("not run"));
      if (o && o->verdict == Verdict::reproduced) under += (under.empty() ? "" : ", ") + readings[r].id;
      record_outcome(numbers, "claim." + e.claim->id + "." + readings[r].id, e.claim->id + " under " + readings[r].id,
                     o);
    }
    md << " | " << (under.empty() ? "none" : under) << " |\n";
  }
  md << "| **reproduced / inconclusive / not reproduced** | | |";
  for (size_t r = 0; r < readings.size(); ++r) md << " | **" << counts_text(counts.all[r]) << "**";
  md << " | |\n\n";

  md << "Our numbers behind each verdict (value [95% interval]; the paired notes are descriptive and do not "
        "decide):\n\n";
  for (size_t r = 0; r < readings.size(); ++r) {
    md << "#### " << readings[r].title << " (" << readings[r].id << ")\n\n| figure | paper's claim | ours | verdict "
          "|\n|---|---|---|---|\n";
    for (const auto& e : claims) {
      if (e.claim->kind != ClaimKind::learning_curve || !e.outcomes[r]) continue;
      md << "| " << e.claim->figure << " | " << e.claim->claim << " | " << outcome_text(*e.outcomes[r]) << " | **"
         << verdict_text(*e.outcomes[r]) << "** |\n";
    }
    md << "\n";
  }

  for (ClaimKind kind : {ClaimKind::check, ClaimKind::diagnostic}) {
    const bool check = kind == ClaimKind::check;
    md << (check ? "### Checks (reading-independent)\n\nJudged once, on the as-written experiments (Fig. 2 has no "
                   "actor and no evaluation; the costs follow from the updates' complexity). Counted apart from the "
                   "claims.\n\n"
                 : "### Diagnostics (never counted)\n\nShown for what they explain, not as claims: they cannot hold by "
                   "construction.\n\n")
       << "| figure | " << (check ? "check" : "diagnostic") << " | paper | region (decides) | ours | verdict "
       << "|\n|---|---|---|---|---|---|\n";
    for (const auto& e : claims) {
      if (e.claim->kind != kind) continue;
      md << "| " << e.claim->figure << " | " << e.claim->claim << " | " << e.claim->paper << " | "
         << regions_text(*e.claim) << " | " << (e.outcomes[0] ? outcome_text(*e.outcomes[0]) : "not run") << " | **"
         << (e.outcomes[0] ? verdict_text(*e.outcomes[0]) : "not run") << "** |\n";
      record_outcome(numbers, (check ? "check." : "diagnostic.") + e.claim->id, e.claim->id, e.outcomes[0]);
    }
    md << "\n";
  }
}

// The evaluation policy is the paper's silence too: per task, the success rate at the paper's
// iteration under each reading, and whether the tasks need different evaluation policies.
void write_evaluation_policy(std::ostream& md, const ReportContext& ctx) {
  const auto& readings = paper_readings();
  struct Probe {
    const char* task;
    int iteration;  ///< the paper's iteration of the task's claims
  };
  const Probe probes[] = {{"pendulum", 30}, {"mountain_car", 3}};
  md << "### Greedy or stochastic evaluation\n\nThe paper never says whether its curves evaluate the Gibbs policy "
        "or its greedy action. Success rate at the paper's iteration of each task's claims (pendulum 30, car 3), "
        "over the runs of all four algorithms on the analytic models:\n\n| task";
  for (const auto& r : readings) md << " | " << r.id;
  md << " |\n|---";
  for (size_t i = 0; i < readings.size(); ++i) md << "|---";
  md << "|\n";
  // per task: does greedy evaluation raise (+1) or lower (-1) the success rate under each clock?
  std::map<std::string, std::vector<int>> greedy_effect;
  for (const Probe& p : probes) {
    const int it = std::min(p.iteration, task_iterations(ctx, p.task));
    std::vector<double> mean(readings.size(), kNaN);
    md << "| " << p.task << " (after " << it << ")";
    for (size_t r = 0; r < readings.size(); ++r) {
      std::vector<double> pooled;
      for (const char* a : kAlgorithms)
        for (double x : metric_runs(find_job(ctx, reading_variant(readings[r]), p.task, "analytic", a), it,
                                    &IterationMetrics::success_rate))
          pooled.push_back(x);
      const MeanInterval m = mean_interval(pooled);
      mean[r] = m.n ? m.mean : kNaN;
      md << " | " << fmt_mi(m);
    }
    md << " |\n";
    // pair each stochastic reading with the greedy reading of the same clock
    for (size_t r = 0; r < readings.size(); ++r) {
      if (readings[r].params.count("eval_greedy")) continue;
      for (size_t g = 0; g < readings.size(); ++g) {
        ParamMap with_greedy = readings[r].params;
        with_greedy["eval_greedy"] = "true";
        if (readings[g].params != with_greedy || !std::isfinite(mean[r]) || !std::isfinite(mean[g])) continue;
        greedy_effect[p.task].push_back(mean[g] > mean[r] + 0.05 ? 1 : mean[g] < mean[r] - 0.05 ? -1 : 0);
      }
    }
  }
  md << "\n";
  auto has = [&](const char* task, int effect) {
    const auto& e = greedy_effect[task];
    return std::find(e.begin(), e.end(), effect) != e.end();
  };
  auto effect_text = [&](const char* task, const std::string& what) {
    const bool up = has(task, 1), down = has(task, -1);
    if (up && down) return "raises or lowers (depending on the clock) " + what;
    if (up) return "raises " + what;
    if (down) return "lowers " + what;
    return "leaves " + what + " within 0.05";
  };
  md << "Against the stochastic policy under the same step-size clock, greedy evaluation "
     << effect_text("pendulum", "the pendulum's success rate") << " and "
     << effect_text("mountain_car", "the mountain car's") << ". ";
  if ((has("pendulum", 1) && has("mountain_car", -1)) || (has("pendulum", -1) && has("mountain_car", 1)))
    md << "No single evaluation rule serves both tasks, so the paper's figures cannot all come from one evaluation "
          "protocol as we read them. This report does not choose per task; the verdict table judges every claim "
          "under both rules.";
  md << "\n\n";
}

void write_table1(std::ostream& md, const Table1& table1) {
  md << "\n## Table I: training time per run\n\nCPU seconds of training (sampling, critic and actor updates; "
        "evaluation excluded) per run, mean over runs, on this machine; the paper's seconds were measured on its "
        "machine, so only the ratios compare.\n\n"
     << table1.markdown << "\n";
}

// The episode return (the standard metric beside the paper's steps and success) at each paper
// task's last iteration, per backend and algorithm, over the runs of the main reading.
void write_returns(std::ostream& md, const ReportContext& ctx) {
  md << "## Episode return at the last iteration\n\nMean undiscounted return of the evaluation episodes "
        "(mean [95% interval] over the runs; `mean_return` in raw.csv and summary.csv). The paper reports steps and "
        "success only.\n\n| task | backend | iteration";
  for (const char* a : kAlgorithms) md << " | " << a;
  md << " |\n|---|---|---|---|---|---|---|\n";
  for (const auto& id : paper_task_ids()) {
    if (!find_task(id).reports("mean_return")) continue;
    const int it = task_iterations(ctx, id);
    for (const char* backend : kBackends) {
      if (!find_job(ctx, "", id, backend, kAlgorithms[0])) continue;
      md << "| " << id << " | " << backend << " | " << it;
      for (const char* a : kAlgorithms)
        md << " | " << fmt_mi(metric_at(find_job(ctx, "", id, backend, a), it, &IterationMetrics::mean_return));
      md << " |\n";
    }
  }
  md << "\n";
}

void write_costs(std::ostream& md, const ReportContext& ctx) {
  md << "## Cost of each experiment\n\nCPU seconds summed over runs (training, evaluation); with T worker threads "
        "the wall time is about their sum divided by T.\n\n| experiment | runs | training CPU s | evaluation CPU s |\n"
        "|---|---|---|---|\n";
  for (const auto& j : *ctx.jobs) {
    double train = 0, eval = 0;
    for (const auto& r : j.runs) {
      train += r.train_cpu_seconds;
      eval += r.eval_cpu_seconds;
    }
    md << "| " << experiment_name(j) << " | " << j.runs.size() << " | " << fmt(train, 4) << " | " << fmt(eval, 4)
       << " |\n";
  }
}

void write_figures(std::ostream& md, const ReportContext& ctx) {
  md << "\n## Figures\n\n";
  md << "![Fig. 2](fig2/fig2.png)\n\n![Fig. 3](figures/fig3.png)\n\n![Fig. 4](figures/fig4-cipg-rrc.png)\n\n";
  for (const Reading& r : paper_readings()) {
    const std::string suffix = reading_variant(r).empty() ? "" : "-" + r.id;
    md << "Figs. 6-7 and 9-10 under the reading **" << r.id << "** (" << r.settings << "):\n\n";
    for (const char* stem : {"fig6", "fig7", "fig9", "fig10"})
      md << "![" << stem << suffix << "](figures/" << stem << suffix << ".png)\n\n";
  }
  if (ctx.backend == "physics")
    for (const Reading& r : paper_readings()) {
      if (!r.physics) continue;
      const std::string suffix = reading_variant(r).empty() ? "" : "-" + r.id;
      for (const char* stem : {"fig6-bullet", "fig7-bullet", "fig9-box2d", "fig10-box2d"})
        md << "![" << stem << suffix << "](figures/" << stem << suffix << ".png)\n\n";
    }
  if (!ctx.videos.empty()) {
    md << "Videos of final policies (one evaluation episode each, run 0):\n\n";
    for (const auto& [title, path] : ctx.videos) md << "- [" << title << "](" << path << ")\n";
    md << "\n";
  }
  md << "Every figure is also an SVG, with its data (.dat) and gnuplot script (.gp) beside it. Per-run raw results "
        "are in each experiment folder (raw.csv, runs.csv, summary.csv, runs/*.json, policies/*.json).\n\n";
}

void write_fig2_numbers(std::ostream& md, const ReportContext& ctx) {
  const Fig2Result& f2 = *ctx.fig2;
  const Fig2Checkpoints k = fig2_checkpoints(ctx.fig2_params);
  md << "## Fig. 2 numbers\n\n| critic | xi | theta norm at " << k.early << " | at " << k.mid << " | at " << k.end
     << " |\n|---|---|---|---|---|\n";
  for (const auto& c : f2.curves)
    md << "| " << c.critic << " | " << fmt(c.xi) << " | " << fmt(fig2_norm_at(f2, c.critic, k.early)) << " | "
       << fmt(fig2_norm_at(f2, c.critic, k.mid)) << " | " << fmt(fig2_norm_at(f2, c.critic, k.end)) << " |\n";
  md << "\nCrossings of the mean curves: ";
  for (size_t i = 0; i < f2.crossings.size(); ++i) {
    const auto& c = f2.crossings[i];
    md << (i ? "; " : "") << c.a << " x " << c.b << " at " << (c.sample < 0 ? std::string("none") : fmt(c.sample, 4));
  }
  md << ".\n\n";
}

void write_open_choices(std::ostream& md) {
  md << "## OPEN choices used (docs/reading.md)\n\n"
        "Every OPEN choice is a parameter (`cipg run --list-params`); the sensitivity section varies the ones that "
        "move claims.\n\n"
        "| choice | value here | varied in |\n|---|---|---|\n"
        "| chain reward timing | entered (r_{t+1} = r(s_{t+1})) | ablation chain-reward-left |\n"
        "| chain feature width sigma (`chain_sigma`; the OCR reads 7) | 4 | sensitivity: 2, 3, 5, 7 |\n"
        "| FRRC weight per update (`critic_frrc_weight`) | 2n xi, the paper's Fig. 2 argument | Fig. 2 (literal xi: "
        "diagnostic), ablation chain-frrc-literal |\n"
        "| psi policy (`psi_policy`) | the actor's current u | sensitivity: behaviour u_b (chain, pendulum, car) |\n"
        "| actor step-size clock (`beta_clock`; eq. 30 garbled) | every reading: samples (as written), iterations, "
        "samples since the iteration began (restart) | readings; sensitivity: restart, stochastic (car) |\n"
        "| step-size form beta0 beta_c / (beta_c + t) | the paper's two constants; any exponent of t in (1/2, 1] "
        "meets eq. 10 as well (a choice) | not varied |\n"
        "| evaluation policy (`eval_greedy`) | every reading: stochastic Gibbs policy or greedy | readings |\n"
        "| critic xi on the pendulum and the car (`critic_xi`; the paper gives xi for Figs. 2-4 only) | 1e-4 (CIPG, "
        "c-PG), 1 (RLSTD-PG) | sensitivity: pendulum 0.01 and 1, car 1e-6 (CIPG) |\n"
        "| mountain-car gamma (`gamma`) | 0.99 | sensitivity: 0.95 |\n"
        "| mountain-car position normalisation (`car_position_offset`, `car_position_scale`) | raw x (0, 1); the "
        "paper says it normalises x to [-1, 1] | sensitivity: -0.35, 0.85 |\n"
        "| Fig. 2 policy | uniform random | not varied |\n"
        "| TD(0) step size | alpha0 0.1, alpha_c 1000 | not varied |\n\n";
}

// Per main reading, the numbers docs/reproduction.md tabulates: each algorithm's mean metrics at
// the iterations the claims read and after the last iteration, with their studentized intervals.
void record_metrics(GeneratedNumbers& numbers, const ReportContext& ctx) {
  struct Probe {
    const char* task;
    std::vector<int> iterations;
    std::vector<std::pair<const char*, double IterationMetrics::*>> metrics;
  };
  const Probe probes[] = {
      {"chain", {4, 6, 20}, {{"mse", &IterationMetrics::mse_vstar}}},
      {"pendulum", {15, 30}, {{"steps", &IterationMetrics::mean_steps}, {"success", &IterationMetrics::success_rate}}},
      {"mountain_car",
       {2, 3, 7, 20},
       {{"steps", &IterationMetrics::mean_steps}, {"success", &IterationMetrics::success_rate}}},
  };
  for (const Reading& r : paper_readings())
    for (const Probe& p : probes)
      for (const char* backend : kBackends)
        for (const char* a : kAlgorithms) {
          const JobRuns j = find_job(ctx, reading_variant(r), p.task, backend, a);
          if (!j) continue;
          for (int it : p.iterations) {
            if (it > j->spec.iterations) continue;
            for (const auto& [name, field] : p.metrics) {
              const Bounds b = std::string(name) == "steps" ? Bounds{0, episode_step_cap(j)}
                               : std::string(name) == "success" ? Bounds{0, 1}
                                                                : Bounds{0, std::numeric_limits<double>::infinity()};
              const std::string key = "metric." + r.id + "." + p.task + (std::string(backend) == "analytic" ? "" : "." + std::string(backend)) +
                                      "." + a + "." + name + "." + std::to_string(it);
              const MeanInterval m = studentized_mean_interval(metric_runs(j, it, field), b);
              numbers.add(key, fmt_mi(m, 4), std::string(a) + " on " + p.task + " (" + backend + "), " + r.id + ": mean " +
                                                 name + " after " + std::to_string(it) + " [95% studentized interval]");
              numbers.add(key + ".mean", fmt(m.mean, 4), std::string(a) + " on " + p.task + ", " + r.id + ": mean " +
                                                             name + " after " + std::to_string(it));
            }
          }
        }
  // Table I ratios as measured
  for (const PaperTime& pt : paper_table1())
    for (const char* backend : kBackends) {
      const JobRuns rrc = find_job(ctx, "", pt.env, backend, "cipg-rrc"), frrc = find_job(ctx, "", pt.env, backend, "cipg-frrc");
      if (!rrc || !frrc) continue;
      numbers.add(std::string("table1.") + pt.env + "." + backend + ".rrc-over-frrc",
                  fmt(mean_train_seconds(rrc) / mean_train_seconds(frrc)),
                  std::string("Table I, ") + pt.env + " (" + backend + "): CIPG-RRC / CIPG-FRRC training CPU time");
    }
}

void write_diverged(std::ostream& md, const ReportContext& ctx) {
  md << "## Diverged runs\n\n";
  int total_diverged = 0;
  for (const auto& j : *ctx.jobs)
    for (const auto& r : j.runs)
      if (r.diverged) {
        if (total_diverged++ == 0) md << "| experiment | run | seed | what |\n|---|---|---|---|\n";
        md << "| " << experiment_name(j) << " | " << r.run << " | " << r.seed << " | " << r.fault_text << " |\n";
      }
  if (total_diverged == 0)
    md << "None: every run of every experiment finished without a numerical fault.\n";
  else
    md << "\nThese runs are excluded from every aggregate above (each summary.csv gives runs_used and "
          "runs_excluded).\n";
}

void write_warnings(std::ostream& md, const ReportContext& ctx) {
  if (ctx.warnings.empty()) return;
  md << "\n## Warnings\n\n";
  for (const auto& w : ctx.warnings) md << "- " << w << '\n';
}

}  // namespace

void write_report(const ReportContext& ctx) {
  const std::vector<Claim> table = paper_claims();
  std::vector<std::string> variants;
  for (const Reading& r : paper_readings()) variants.push_back(reading_variant(r));
  const std::vector<EvaluatedClaim> claims = evaluate_claims(table, ctx, variants);
  const Table1 table1 = measured_table1(ctx);
  write_file_atomic(ctx.out / "table1.csv", table1.csv);

  GeneratedNumbers numbers;
  std::ostringstream md;
  write_header(md, ctx);
  write_verdicts(md, table, claims, ctx, numbers);
  write_evaluation_policy(md, ctx);
  write_table1(md, table1);
  write_returns(md, ctx);
  write_figures(md, ctx);
  write_profile_section(md, ctx);
  write_costs(md, ctx);
  write_fig2_numbers(md, ctx);
  write_open_choices(md);
  if (ctx.profile.sensitivity) write_sensitivity(md, ctx, numbers);
  if (ctx.profile.ablations) write_ablation_tables(md, ctx);
  write_diverged(md, ctx);
  write_warnings(md, ctx);
  record_metrics(numbers, ctx);
  write_file_atomic(ctx.out / "REPORT.md", md.str());
  write_file_atomic(ctx.out / "numbers.md",
                    numbers.markdown("# Numbers of a reproduction (generated)\n\nWritten by `cipg reproduce` (cipg " +
                                     std::string(version()) + ", commit " + git_commit() + "): `" +
                                     ctx.command_line + "`; profile " + ctx.profile.name + ", backend " + ctx.backend +
                                     ", master seed " + std::to_string(ctx.seed) +
                                     ". Every number REPORT.md decides with, under a stable key; README.md and docs/ "
                                     "quote the copies in docs/generated/ (regenerate: scripts/generate_docs.sh)."));
}

}  // namespace cipg
