#include "paper/ablations.h"

#include "paper/report_data.h"

namespace cipg {

std::vector<AblationVariant> ablation_variants() {
  const std::vector<std::string> all = paper_algorithms();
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
    md << "| " << title << " | " << job->spec.algorithm << " | " << fmt(metric_at(job, 4, &IterationMetrics::mse_vstar).mean)
       << " | " << fmt(metric_at(job, chain_its, &IterationMetrics::mse_vstar).mean) << " | " << count(6) << " | "
       << count(chain_its) << " |\n";
  };
  for (const char* a : kAlgorithms) row("baseline (sigma 4, entered, literal)", find_job(ctx, "", "chain", "analytic", a));
  for (const auto& v : ablation_variants())
    if (v.env == "chain")
      for (const auto& a : v.algorithms) row(v.title, find_job(ctx, v.id, "chain", "analytic", a));
}

// an episodic task: mean steps and success rate after the last iteration
void write_episodic_table(std::ostream& md, const ReportContext& ctx, const std::string& env,
                          const std::string& title) {
  const int its = task_iterations(ctx, env);
  md << "\n### " << title << "\n\n| variant | algorithm | mean steps after " << its << " | success after " << its
     << " |\n|---|---|---|---|\n";
  auto row = [&](const std::string& variant, const ReportJob* job) {
    if (!job) return;
    md << "| " << variant << " | " << job->spec.algorithm << " | "
       << fmt_mi(metric_at(job, its, &IterationMetrics::mean_steps), 4) << " | "
       << fmt_mi(metric_at(job, its, &IterationMetrics::success_rate)) << " |\n";
  };
  for (const char* a : kAlgorithms) row("baseline", find_job(ctx, "", env, "analytic", a));
  for (const auto& v : ablation_variants())
    if (v.env == env)
      for (const auto& a : v.algorithms) row(v.title, find_job(ctx, v.id, env, "analytic", a));
}

}  // namespace

void write_ablation_tables(std::ostream& md, const ReportContext& ctx) {
  md << "## Ablations of the OPEN choices\n\nEach row reruns experiments with one choice changed ("
     << ctx.profile.ablation_runs << " runs, " << ctx.profile.ablation_episodes
     << " evaluation episodes); the baseline rows are the main experiments above.\n\n";
  write_chain_table(md, ctx);
  const std::pair<const char*, const char*> episodic[] = {{"pendulum", "Inverted pendulum"},
                                                          {"mountain_car", "Mountain car"}};
  for (const auto& [env, title] : episodic) write_episodic_table(md, ctx, env, title);
  md << "\n";
}

}  // namespace report
}  // namespace cipg
