// REPORT.md and table1.csv: the evaluated claim table (paper/claims.h) and, around it, Table I as
// measured here, the cost of each experiment, the figures, Fig. 2's numbers, the OPEN choices,
// the ablations, every diverged run and the warnings.
#include "paper/report.h"

#include <unistd.h>

#include <cmath>
#include <ctime>
#include <fstream>
#include <sstream>

#include "core/io.h"
#include "paper/ablations.h"
#include "paper/claims.h"
#include "paper/report_data.h"

namespace cipg {
namespace {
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
  csv << "env,backend,algorithm,train_cpu_seconds_per_run_mean,paper_seconds,ratio_to_cipg_frrc,paper_ratio_to_cipg_frrc\n";
  md << "| problem | backend | c-PG | RLSTD-PG | CIPG-RRC | CIPG-FRRC | CIPG-RRC / CIPG-FRRC (paper) |\n|---|---|---|---|---|---|---|\n";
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
  md << "- command: `" << ctx.command_line << "`\n";
  md << "- profile: **" << ctx.profile.name << "** (" << ctx.profile.runs << " runs, " << ctx.profile.eval_episodes
     << " evaluation episodes, iterations " << ids << " " << its_text << ", samples per iteration " << samples
     << "); backend: " << ctx.backend << "; master seed " << ctx.seed << "\n";
  md << "- machine: " << cpu_model() << ", " << sysconf(_SC_NPROCESSORS_ONLN) << " logical CPUs; finished " << date
     << "\n";
  md << "- wall time " << fmt(ctx.wall_seconds, 4) << " s; " << ctx.computed << " runs computed, " << ctx.reused
     << " reused from an earlier interrupted invocation\n\n";
}

void write_verdicts(std::ostream& md, const std::vector<EvaluatedClaim>& claims) {
  int reproduced = 0, not_reproduced = 0, not_comparable = 0;
  for (const auto& c : claims) {
    if (c.outcome.verdict == Verdict::reproduced) ++reproduced;
    else if (c.outcome.verdict == Verdict::not_reproduced) ++not_reproduced;
    else ++not_comparable;
  }
  md << "## Verdicts\n\n" << reproduced << " reproduced, " << not_reproduced << " not reproduced, " << not_comparable
     << " not comparable. Rules: \"about x\" means within a factor 1.5 of x; values are means over runs with 95% "
        "Student-t intervals in brackets; diverged runs are excluded and listed below.\n\n";
  md << "| figure | paper's claim | paper | ours | verdict |\n|---|---|---|---|---|\n";
  for (const auto& c : claims)
    md << "| " << c.claim->figure << " | " << c.claim->claim << " | " << c.claim->paper << " | " << c.outcome.ours
       << " | " << verdict_text(c.outcome) << " |\n";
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
  for (const auto& c : f2.crossings)
    md << c.a << " x " << c.b << " at " << (c.sample < 0 ? std::string("none") : fmt(c.sample, 4)) << "; ";
  md << "\n\n";
}

void write_open_choices(std::ostream& md) {
  md << "## OPEN choices used (docs/reproduction.md)\n\n"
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
  if (total_diverged == 0) md << "None: every run of every experiment finished without a numerical fault.\n";
  else md << "\nThese runs are excluded from every aggregate above (each summary.csv gives runs_used and runs_excluded).\n";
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
  write_verdicts(md, claims);
  write_table1(md, table1);
  write_costs(md, ctx);
  write_figures(md, ctx);
  write_fig2_numbers(md, ctx);
  write_open_choices(md);
  if (ctx.profile.ablations) write_ablation_tables(md, ctx);
  write_diverged(md, ctx);
  write_warnings(md, ctx);
  write_file_atomic(ctx.out / "REPORT.md", md.str());
}

}  // namespace cipg
