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
#include "paper/profiles.h"
#include "paper/readings.h"
#include "paper/report_data.h"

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

// "ours: verdict" for one reading's cell of the verdict table
std::string cell(const std::optional<ClaimOutcome>& o) {
  return o ? o->ours + ": **" + verdict_text(*o) + "**" : std::string("not run under this reading");
}

bool is_reproduced(const std::optional<ClaimOutcome>& o) { return o && o->verdict == Verdict::reproduced; }

// How many claims each reading reproduces, over the claims every reading was run on (the greedy
// readings skip the physics backends, so counting all claims would favour the others).
struct ReadingCounts {
  std::vector<int> reproduced, run;          ///< per reading: reproduced and evaluated, among the common claims
  std::vector<int> reproduced_all, run_all;  ///< per reading, over every claim it was run on
  int best = -1;                             ///< index of the reading with strictly the most reproduced, else -1
};

ReadingCounts count_readings(const std::vector<EvaluatedClaim>& claims) {
  const size_t nr = paper_readings().size();
  ReadingCounts c{std::vector<int>(nr), std::vector<int>(nr), std::vector<int>(nr), std::vector<int>(nr), -1};
  for (const auto& e : claims) {
    bool everywhere = true;
    for (const auto& o : e.outcomes) everywhere = everywhere && o.has_value();
    for (size_t r = 0; r < nr; ++r) {
      if (!e.outcomes[r]) continue;
      c.run_all[r]++;
      c.reproduced_all[r] += is_reproduced(e.outcomes[r]) ? 1 : 0;
      if (!everywhere) continue;
      c.run[r]++;
      c.reproduced[r] += is_reproduced(e.outcomes[r]) ? 1 : 0;
    }
  }
  int top = -1, ties = 0;
  for (size_t r = 0; r < nr; ++r) {
    if (top < 0 || c.reproduced[r] > c.reproduced[static_cast<size_t>(top)]) {
      top = static_cast<int>(r);
      ties = 0;
    } else if (c.reproduced[r] == c.reproduced[static_cast<size_t>(top)]) {
      ++ties;
    }
  }
  c.best = ties == 0 ? top : -1;
  return c;
}

void write_verdicts(std::ostream& md, const std::vector<EvaluatedClaim>& claims, const ReportContext& ctx) {
  const auto& readings = paper_readings();
  const ReadingCounts counts = count_readings(claims);
  md << "## Verdicts\n\n"
        "The paper leaves two choices unstated or garbled that decide its results (docs/reading.md): the clock of the "
        "actor's step size beta_t (Alg. 1 lines 6 and 10 count it by sample; eq. 30 is garbled) and whether the "
        "learned policy is evaluated greedily. The main experiments run under each reading below with the same "
        "protocol and seeds; every claim is judged under each. Rules: \"about x\" means within a factor 1.5 of x; "
        "values are means over runs with 95% percentile-bootstrap intervals of the mean in brackets "
        "(docs/statistics.md); diverged runs are excluded and listed below.\n\n"
        "| reading | settings | claims reproduced (of those run under every reading) | over every claim it ran |\n"
        "|---|---|---|---|\n";
  for (size_t r = 0; r < readings.size(); ++r)
    md << "| " << readings[r].id << " | " << readings[r].settings << " | " << counts.reproduced[r] << " of "
       << counts.run[r] << " | " << counts.reproduced_all[r] << " of " << counts.run_all[r]
       << (readings[r].physics || ctx.backend != "physics" ? "" : " (analytic only)") << " |\n";
  // the two headline columns are the text as written and the iteration clock; a third names the
  // reading that reproduces the most claims when that is neither
  std::vector<size_t> columns = {0, 1};
  if (counts.best > 1) columns.push_back(static_cast<size_t>(counts.best));
  md << "\n";
  if (counts.best >= 0)
    md << "The reading that reproduces the most claims is **" << readings[static_cast<size_t>(counts.best)].id << "** ("
       << readings[static_cast<size_t>(counts.best)].settings << ").";
  else
    md << "No single reading reproduces the most claims (a tie).";
  md << " Claims on Fig. 2 do not depend on either choice (no actor, no evaluation), so their verdict is the same "
        "under every reading.\n\n| figure | paper's claim | paper";
  for (size_t r : columns)
    md << " | " << (r == static_cast<size_t>(counts.best) && r > 1 ? "most claims: " : "") << readings[r].title;
  md << " | reproduced under |\n|---|---|---";
  for (size_t i = 0; i < columns.size(); ++i) md << "|---";
  md << "|---|\n";
  for (const auto& e : claims) {
    md << "| " << e.claim->figure << " | " << e.claim->claim << " | " << e.claim->paper;
    for (size_t r : columns)
      md << " | " << (e.claim->reading_independent && r > 0 ? "as written" : cell(e.outcomes[r]));
    std::string under;
    for (size_t r = 0; r < readings.size(); ++r)
      if (is_reproduced(e.outcomes[r])) under += (under.empty() ? "" : ", ") + readings[r].id;
    md << " | " << (under.empty() ? "none" : under) << " |\n";
  }
  md << "| **claims reproduced** | | |";
  for (size_t r : columns) md << " **" << counts.reproduced_all[r] << " of " << counts.run_all[r] << "** |";
  md << " |\n\n";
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
        "| choice | value here |\n|---|---|\n"
        "| chain reward timing | entered (r_{t+1} = r(s_{t+1})) |\n"
        "| chain feature width sigma | 4 |\n"
        "| FRRC weight per update | 2n xi, the paper's Fig. 2 argument (Fig. 2 and an ablation also show literal xi) "
        "|\n"
        "| psi policy | the actor's current u |\n"
        "| actor step-size clock (eq. 30 garbled) | every reading above: t = global sample count (as written) or "
        "completed iterations |\n"
        "| evaluation policy | every reading above: stochastic Gibbs policy or greedy |\n"
        "| critic xi on the pendulum and the car (the paper gives xi for Figs. 2-4 only) | 1e-4 (CIPG, c-PG), 1 "
        "(RLSTD-PG); the car's CIPG critics also with 1e-6 (ablation) |\n"
        "| mountain-car gamma | 0.99 |\n"
        "| Fig. 2 policy | uniform random |\n"
        "| TD(0) step size | alpha0 0.1, alpha_c 1000 |\n\n";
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
  const std::vector<EvaluatedClaim> claims = evaluate_claims(table, ctx);
  const Table1 table1 = measured_table1(ctx);
  write_file_atomic(ctx.out / "table1.csv", table1.csv);

  std::ostringstream md;
  write_header(md, ctx);
  write_verdicts(md, claims, ctx);
  write_evaluation_policy(md, ctx);
  write_table1(md, table1);
  write_figures(md, ctx);
  write_profile_section(md, ctx);
  write_costs(md, ctx);
  write_fig2_numbers(md, ctx);
  write_open_choices(md);
  if (ctx.profile.ablations) write_ablation_tables(md, ctx);
  write_diverged(md, ctx);
  write_warnings(md, ctx);
  write_file_atomic(ctx.out / "REPORT.md", md.str());
}

}  // namespace cipg
