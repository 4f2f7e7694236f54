#include "paper/sensitivity.h"

#include <algorithm>

#include "paper/claims.h"
#include "paper/numbers.h"
#include "paper/readings.h"
#include "paper/report_data.h"

namespace cipg {

std::vector<SensitivityVariant> sensitivity_variants() {
  const std::vector<std::string> all = paper_algorithms(), cipg = {"cipg-rrc", "cipg-frrc"};
  std::vector<SensitivityVariant> v;
  // chain (the iteration clock: the reading under which its claims come closest)
  v.push_back({"chain-default", "chain", "iteration-clock", "", "default", {}, all, false});
  for (const char* sigma : {"2", "3", "5", "7"})
    v.push_back({std::string("chain-sigma") + sigma, "chain", "iteration-clock", "chain_sigma (features)",
                 std::string(sigma) + " (default 4; the OCR reads 7)", {{"chain_sigma", sigma}}, all, false});
  v.push_back({"chain-psi-behaviour", "chain", "iteration-clock", "psi_policy (CIPG)", "behaviour (default current)",
               {{"psi_policy", "behaviour"}}, cipg, false});
  // pendulum (iteration clock, greedy: the only reading under which it balances); no default row at
  // the sensitivity scale (its runs are the costliest): c-PG and RLSTD-PG come from the main runs
  // of the reading, paired by seed over the first runs
  for (const char* xi : {"0.01", "1"})
    v.push_back({std::string("pendulum-xi") + xi, "pendulum", "iteration-clock-greedy", "critic_xi (CIPG)",
                 std::string(xi) + " (default 1e-4; OPEN for this task)", {{"critic_xi", xi}}, cipg, false});
  // mountain car (iteration clock, stochastic evaluation), sensitivity scale
  v.push_back({"car-default", "mountain_car", "iteration-clock", "", "default", {}, all, false});
  v.push_back({"car-gamma0.95", "mountain_car", "iteration-clock", "gamma", "0.95 (default 0.99; OPEN)",
               {{"gamma", "0.95"}}, all, false});
  v.push_back({"car-normalised", "mountain_car", "iteration-clock", "car_position_offset, car_position_scale",
               "-0.35, 0.85: x normalised to [-1, 1] as the paper says (default 0, 1: raw x)",
               {{"car_position_offset", "-0.35"}, {"car_position_scale", "0.85"}}, all, false});
  v.push_back({"car-psi-behaviour", "mountain_car", "iteration-clock", "psi_policy (CIPG)",
               "behaviour (default current)", {{"psi_policy", "behaviour"}}, cipg, false});
  v.push_back({"car-restart-clock", "mountain_car", "iteration-clock", "beta_clock",
               "restart (samples since the iteration began; stochastic evaluation)", {{"beta_clock", "restart"}}, all,
               false});
  // the car's CIPG critics with xi = 1e-6 at the main protocol's scale (the README's former
  // post-hoc "786 and 799 steps" under the iteration clock, now judged by the claims' rules)
  v.push_back({"car-xi1e-6", "mountain_car", "iteration-clock", "critic_xi (CIPG)", "1e-6 (default 1e-4; OPEN)",
               {{"critic_xi", "1e-06"}}, cipg, true});
  return v;
}

std::string sensitivity_variant(const SensitivityVariant& v) { return "sensitivity/" + v.id; }

namespace {

const Reading& reading_named(const std::string& id) {
  for (const Reading& r : paper_readings())
    if (r.id == id) return r;
  return paper_readings().front();
}

}  // namespace

std::string sensitivity_baseline(const SensitivityVariant& v) {
  if (!v.full_scale)
    for (const SensitivityVariant& d : sensitivity_variants())
      if (d.task == v.task && d.reading == v.reading && !d.full_scale && d.value == "default")
        return d.id == v.id ? reading_variant(reading_named(v.reading)) : sensitivity_variant(d);
  return reading_variant(reading_named(v.reading));
}

SensitivityScale sensitivity_scale(const SensitivityVariant& v, const ReproduceProfile& profile) {
  int last = 0;
  for (const report::Claim& c : report::paper_claims())
    if (c.task == v.task && c.backend == "analytic") last = std::max(last, c.last_iteration);
  const int its = std::min(profile.task_iterations(find_task(v.task)), std::max(last, 1));
  if (v.full_scale) return {profile.runs, profile.eval_episodes, its};
  return {profile.sensitivity_runs, profile.sensitivity_episodes, its};
}

namespace report {

void write_sensitivity(std::ostream& md, const ReportContext& ctx, GeneratedNumbers& numbers) {
  const std::vector<Claim> table = paper_claims();
  const std::vector<SensitivityVariant> variants = sensitivity_variants();
  md << "## Sensitivity to the OPEN settings\n\n"
        "Each row reruns one task's experiments with one OPEN setting changed (docs/reading.md), on top of the "
        "named reading, and judges the task's claims by the same rules and regions as the verdict table. Rows at "
        "the sensitivity scale use "
     << ctx.profile.sensitivity_runs << " runs and " << ctx.profile.sensitivity_episodes
     << " evaluation episodes (fewer than the main experiments' " << ctx.profile.runs << " and "
     << ctx.profile.eval_episodes
     << ", so their intervals are wider and more verdicts are inconclusive) and are compared with the default "
        "row at the same scale (the pendulum has none: its rows are compared with the main experiments); rows "
        "marked full scale use the main protocol and are compared with the main experiments of their reading. A "
        "setting that only concerns the CIPG algorithms reruns CIPG-RRC and CIPG-FRRC; c-PG and RLSTD-PG come from "
        "the row it is compared with, paired by seed over the runs both have (the pendulum's from the main "
        "experiments' first runs, evaluated on more episodes). No row runs more iterations than the task's claims "
        "read.\n\n";
  for (const char* task : {"chain", "pendulum", "mountain_car"}) {
    std::vector<const Claim*> claims;
    for (const Claim& c : table)
      if (c.task == task && c.backend == "analytic" && c.kind == ClaimKind::learning_curve) claims.push_back(&c);
    // the rows of this task: each baseline once, before the variants compared with it
    std::vector<std::pair<std::string, const SensitivityVariant*>> rows;  // (variant, its definition)
    for (const SensitivityVariant& v : variants) {
      if (v.task != task) continue;
      const std::string base = sensitivity_baseline(v);
      const bool base_shown = std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return r.first == base; });
      if (!base_shown && base.rfind("sensitivity/", 0) != 0) rows.push_back({base, nullptr});
      rows.push_back({sensitivity_variant(v), &v});
    }
    if (rows.empty() || !find_job(ctx, rows.back().first, task, "analytic", "cipg-rrc")) continue;
    md << "### " << find_task(task).title << "\n\n| setting | value | reading | runs x episodes, iterations";
    for (const Claim* c : claims) md << " | " << c->figure << ": " << c->claim;
    md << " | reproduced / inconclusive / not reproduced |\n|---|---|---|---";
    for (size_t i = 0; i <= claims.size(); ++i) md << "|---";
    md << "|\n";
    for (const auto& [variant, def] : rows) {
      const JobRuns probe = find_job(ctx, variant, task, "analytic", "cipg-rrc");
      if (!probe) continue;
      std::string reading_id;
      for (const Reading& r : paper_readings())
        if (reading_variant(r) == variant) reading_id = r.id;
      if (def) reading_id = def->reading;
      const std::string key = "sens." + (def ? def->id : "main-" + reading_id) + "." + task;
      md << "| " << (def ? (def->setting.empty() ? "every OPEN setting at its default" : def->setting) : "main experiments")
         << " | " << (def ? def->value : "default") << " | " << reading_id << " | " << probe->spec.runs << " x "
         << probe->spec.evaluation.episodes << ", " << probe->spec.iterations
         << (def && def->full_scale ? " (full scale)" : "") << (def ? "" : " (full scale)");
      int counts[3] = {0, 0, 0};
      for (const Claim* c : claims) {
        const std::optional<ClaimOutcome> o = c->check(ctx, variant, *c);
        if (!o) {
          md << " | not run";
          continue;
        }
        md << " | **" << verdict_text(*o) << "**";
        if (!o->parts.empty()) md << ": " << outcome_text(*o);
        counts[0] += o->verdict == Verdict::reproduced ? 1 : 0;
        counts[1] += o->verdict == Verdict::inconclusive ? 1 : 0;
        counts[2] += o->verdict == Verdict::not_reproduced ? 1 : 0;
        numbers.add(key + "." + c->id, verdict_text(*o), "sensitivity row " + variant + ": verdict of " + c->id);
        for (const ClaimPart& p : o->parts)
          numbers.add(key + "." + c->id + "." + key_of(p.label), fmt_mi(p.value, 4),
                      "sensitivity row " + variant + ": " + p.label);
      }
      md << " | " << counts[0] << " / " << counts[1] << " / " << counts[2] << " |\n";
      numbers.add(key + ".counts", std::to_string(counts[0]) + " / " + std::to_string(counts[1]) + " / " +
                                       std::to_string(counts[2]),
                  "sensitivity row " + variant + ": claims reproduced / inconclusive / not reproduced");
    }
    md << "\n";
  }
}

}  // namespace report
}  // namespace cipg
