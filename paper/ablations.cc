#include "paper/ablations.h"

#include <algorithm>

#include "paper/readings.h"
#include "paper/report_data.h"

namespace cipg {

std::vector<AblationVariant> ablation_variants() {
  const std::vector<std::string> all = paper_algorithms();
  const std::vector<std::string> cipg = {"cipg-rrc", "cipg-frrc"};
  return {
      {"chain-sigma3", "chain feature width sigma = 3 (default 4)", "chain", all, {}, {{"chain_sigma", "3"}}, ""},
      {"chain-sigma5", "chain feature width sigma = 5 (default 4)", "chain", all, {}, {{"chain_sigma", "5"}}, ""},
      {"chain-reward-left",
       "chain reward of the state left (default: entered)",
       "chain",
       all,
       {{"reward_timing", "left"}},
       {},
       ""},
      {"chain-frrc-literal",
       "FRRC weight xi per update, read literally (default: 2n xi)",
       "chain",
       {"cipg-frrc"},
       {},
       {{"critic_frrc_weight", "literal"}},
       ""},
      {"car-xi1e-6",
       "mountain car, CIPG critics with xi = 1e-6 (default 1e-4; OPEN for this task)",
       "mountain_car",
       cipg,
       {},
       {{"critic_xi", "1e-06"}},
       ""},
      {"car-xi1e-6-iteration",
       "mountain car, xi = 1e-6 with the iteration clock",
       "mountain_car",
       cipg,
       {},
       {{"critic_xi", "1e-06"}, {"beta_clock", "iteration"}},
       "iteration-clock"},
  };
}

namespace report {
namespace {

// chain: MSE against V* and the states with a near-optimal policy, after iteration 4/6 and the last
void write_chain_table(std::ostream& md, const ReportContext& ctx) {
  const int chain_its = task_iterations(ctx, "chain");
  md << "### Chain walk\n\n| variant | algorithm | MSE vs V* after 4 | after " << chain_its
     << " | states with P(optimal) >= 0.9 after 6 | after " << chain_its << " |\n|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& title, const ReportJob* job) {
    if (!job) return;
    auto count = [&](int it) {
      const auto p = optimal_action_probability(job, it);
      int g = 0;
      for (double v : p) g += v >= 0.9 ? 1 : 0;
      return p.empty() ? std::string("n/a") : std::to_string(g) + "/" + std::to_string(p.size());
    };
    md << "| " << title << " | " << job->spec.algorithm << " | "
       << fmt(metric_at(job, 4, &IterationMetrics::mse_vstar).mean) << " | "
       << fmt(metric_at(job, chain_its, &IterationMetrics::mse_vstar).mean) << " | " << count(6) << " | "
       << count(chain_its) << " |\n";
  };
  for (const char* a : kAlgorithms)
    row("baseline (sigma 4, entered, 2n xi)", find_job(ctx, "", "chain", "analytic", a));
  for (const auto& v : ablation_variants())
    if (v.env == "chain")
      for (const auto& a : v.algorithms) row(v.title, find_job(ctx, v.id, "chain", "analytic", a));
}

// an episodic task: mean steps and success rate after iteration `early` and after the last; each
// variant's rows follow the rows of the reading it is compared with
void write_episodic_table(std::ostream& md, const ReportContext& ctx, const std::string& env, const std::string& title,
                          int early) {
  const int its = task_iterations(ctx, env);
  early = std::min(early, its);
  md << "\n### " << title << "\n\n| variant | algorithm | mean steps after " << early << " | success after " << early
     << " | mean steps after " << its << " | success after " << its << " |\n|---|---|---|---|---|---|\n";
  auto row = [&](const std::string& variant, const ReportJob* job) {
    if (!job) return;
    md << "| " << variant << " | " << job->spec.algorithm;
    for (int it : {early, its})
      md << " | " << fmt_mi(metric_at(job, it, &IterationMetrics::mean_steps), 4) << " | "
         << fmt_mi(metric_at(job, it, &IterationMetrics::success_rate));
    md << " |\n";
  };
  std::vector<std::string> shown;  // readings whose rows are already in the table
  auto reading_rows = [&](const std::string& id) {
    for (const auto& s : shown)
      if (s == id) return;
    shown.push_back(id);
    for (const Reading& r : paper_readings())
      if (r.id == id || (id.empty() && reading_variant(r).empty()))
        for (const char* a : kAlgorithms)
          row("reading: " + r.id + " (" + r.settings + ")", find_job(ctx, reading_variant(r), env, "analytic", a));
  };
  reading_rows("");
  for (const auto& v : ablation_variants())
    if (v.env == env) {
      reading_rows(v.baseline_reading);
      for (const auto& a : v.algorithms) row(v.title, find_job(ctx, v.id, env, "analytic", a));
    }
}

}  // namespace

void write_ablation_tables(std::ostream& md, const ReportContext& ctx) {
  md << "## Ablations of the OPEN choices\n\nEach row reruns experiments with one choice changed ("
     << ctx.profile.ablation_runs << " runs, " << ctx.profile.ablation_episodes
     << " evaluation episodes); the rows marked \"reading\" are the main experiments of that reading ("
     << ctx.profile.runs << " runs, " << ctx.profile.eval_episodes << " episodes).\n\n";
  write_chain_table(md, ctx);
  write_episodic_table(md, ctx, "mountain_car", "Mountain car", 3);  // Figs. 9-10 read after 3 iterations
  md << "\n";
}

}  // namespace report
}  // namespace cipg
