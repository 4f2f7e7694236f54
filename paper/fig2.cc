#include "paper/fig2.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>

#include "algorithms/critic.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "core/thread_pool.h"
#include "envs/chain_walk/chain_walk.h"
#include "envs/registry.h"
#include "experiments/plot.h"
#include "experiments/runner.h"

namespace cipg {
namespace fs = std::filesystem;

void Fig2Params::bind(ParamList& p) {
  p.integer("samples", samples, "", "i.i.d. samples per run", {1, 1e8});
  p.integer("runs", runs, "", "independent runs", {1, 1e6});
  p.unsigned64("seed", seed, "master seed");
  p.integer("record_every", record_every, "samples", "record the norms every this many samples", {1, 1e8});
  p.enumeration("policy", policy, {"uniform", "optimal"}, "the fixed policy evaluated");
  p.real("gamma", gamma, "", "discount factor", {0, 1});
  p.real("rlstd_xi", rlstd_xi, "", "RLSTD regularisation", {1e-300, 1e300});
  p.real("rc_xi", rc_xi, "", "RC regularisation", {1e-300, 1e300});
  p.real("rrc_xi", rrc_xi, "", "RRC regularisation", {1e-300, 1e300});
  p.real("frrc_xi", frrc_xi, "", "FRRC regularisation (2n and literal weight variants)", {1e-300, 1e300});
  features.bind(p);
}

const NormCurve& Fig2Result::curve(const std::string& critic) const {
  for (const auto& c : curves)
    if (c.critic == critic) return c;
  throw std::out_of_range("no curve " + critic);
}

namespace {

struct CriticSetup {
  std::string name;
  CriticKind kind;
  double xi;
  CriticParams::FrrcWeight weight;
};

std::vector<CriticSetup> setups(const Fig2Params& p) {
  using W = CriticParams::FrrcWeight;
  return {{"rlstd", CriticKind::kRlstd, p.rlstd_xi, W::kLiteral},
          {"rc", CriticKind::kRc, p.rc_xi, W::kLiteral},
          {"rrc", CriticKind::kRrc, p.rrc_xi, W::kLiteral},
          {"frrc", CriticKind::kFrrc, p.frrc_xi, W::kTwoN},
          {"frrc-literal", CriticKind::kFrrc, p.frrc_xi, W::kLiteral}};
}

// norms[critic][record] for one run; NaN after a fault
std::vector<std::vector<std::pair<double, double>>> one_run(const Fig2Params& p, const ParamMap& env_params,
                                                            uint64_t seed) {
  auto env = make_environment("chain", "analytic", env_params);
  env->seed(derive_seed(seed, 2));
  Rng rng(derive_seed(seed, 1));
  const auto features = make_feature_map(p.features, env->spec());
  const int n = features->dim();
  const int n_states = static_cast<int>(env->spec().state.high[0]);
  const auto list = setups(p);
  std::vector<std::unique_ptr<Critic>> critics;
  for (const auto& s : list) {
    CriticParams cp;
    cp.xi = s.xi;
    cp.frrc_weight = s.weight;
    critics.push_back(make_critic(s.kind, n, cp));
  }
  std::vector<std::vector<std::pair<double, double>>> out(list.size());
  Eigen::VectorXd phi(n), phi_next(n);
  double state[1], obs[1];
  for (int k = 1; k <= p.samples; ++k) {
    if ((k & 1023) == 0 && interrupt_requested()) return {};  // run_fig2 throws Interrupted
    env->sample_state(rng, {state, 1});
    env->set_state({state, 1});
    features->compute({state, 1}, phi);
    const double p_left =
        p.policy == Fig2Params::Policy::kUniform ? 0.5 : (2 * (static_cast<int>(state[0]) - 1) < n_states ? 1.0 : 0.0);
    const int action = rng.bernoulli(p_left) ? kChainLeft : kChainRight;
    const StepResult r = env->step(action, {obs, 1});
    features->compute({obs, 1}, phi_next);
    for (size_t c = 0; c < critics.size(); ++c) critics[c]->update(phi, r.reward, p.gamma * r.discount(), phi_next);
    if (k % p.record_every == 0) {
      for (size_t c = 0; c < critics.size(); ++c) {
        const bool ok = !critics[c]->fault();
        out[c].emplace_back(ok ? critics[c]->theta().norm() : std::nan(""), ok ? critics[c]->weights().norm() : std::nan(""));
      }
    }
  }
  return out;
}

std::vector<Crossing> find_crossings(const Fig2Result& r) {
  std::vector<Crossing> out;
  const std::pair<const char*, const char*> pairs[] = {
      {"rc", "rrc"}, {"rc", "frrc"}, {"rc", "frrc-literal"}, {"rrc", "frrc"}, {"rrc", "frrc-literal"}, {"rlstd", "rrc"}};
  for (const auto& [a, b] : pairs) {
    const NormCurve& ca = r.curve(a);
    const NormCurve& cb = r.curve(b);
    Crossing c{a, b, -1};
    for (size_t i = 1; i < r.sample_counts.size(); ++i) {
      const double d0 = ca.theta_norm[i - 1].mean - cb.theta_norm[i - 1].mean;
      const double d1 = ca.theta_norm[i].mean - cb.theta_norm[i].mean;
      if (std::isfinite(d0) && std::isfinite(d1) && ((d0 < 0) != (d1 < 0))) {
        const double x0 = r.sample_counts[i - 1], x1 = r.sample_counts[i];
        c.sample = x0 + (x1 - x0) * d0 / (d0 - d1);
        break;
      }
    }
    out.push_back(c);
  }
  return out;
}

}  // namespace

Fig2Result run_fig2(const Fig2Params& p, const ParamMap& env_params, int threads, const std::function<void(int)>& on_run) {
  require_input(p.record_every <= p.samples, "figure fig2: record_every (" + std::to_string(p.record_every) +
                                                  ") must not exceed samples (" + std::to_string(p.samples) +
                                                  "): no norm would be recorded");
  make_feature_map(p.features, make_environment("chain", "analytic", env_params)->spec());  // validate before the workers
  std::vector<std::vector<std::vector<std::pair<double, double>>>> per_run(static_cast<size_t>(p.runs));
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::atomic<int> finished{0};
  run_workers(
      std::min(resolve_threads(threads), p.runs),
      [&] {
        for (int r = next++; r < p.runs && !failed && !interrupt_requested(); r = next++) {
          per_run[static_cast<size_t>(r)] = one_run(p, env_params, derive_seed(p.seed, 0xF162, static_cast<uint64_t>(r)));
          const int n = ++finished;
          if (on_run) on_run(n);
        }
      },
      [&] { failed = true; });
  if (interrupt_requested()) throw Interrupted();  // some runs are missing or cut short

  Fig2Result result;
  const int records = p.samples / p.record_every;
  for (int i = 1; i <= records; ++i) result.sample_counts.push_back(i * p.record_every);
  const auto list = setups(p);
  for (size_t c = 0; c < list.size(); ++c) {
    NormCurve curve;
    curve.critic = list[c].name;
    curve.xi = list[c].xi;
    for (const auto& run : per_run)
      if (!run[c].empty() && !std::isfinite(run[c].back().first)) ++curve.diverged_runs;
    for (const auto& run : per_run) {
      std::vector<double> norms;
      for (int i = 0; i < records; ++i) norms.push_back(run[c][static_cast<size_t>(i)].first);
      curve.theta_runs.push_back(std::move(norms));
    }
    for (int i = 0; i < records; ++i) {
      std::vector<double> theta, rho;
      for (const auto& run : per_run) {
        theta.push_back(run[c][static_cast<size_t>(i)].first);
        rho.push_back(run[c][static_cast<size_t>(i)].second);
      }
      curve.theta_norm.push_back(mean_interval(theta));
      curve.rho_norm.push_back(mean_interval(rho));
    }
    result.curves.push_back(std::move(curve));
  }
  result.crossings = find_crossings(result);
  return result;
}

std::string fig2_config_text(const Fig2Params& params, const ParamMap& env_params) {
  Fig2Params copy = params;
  ParamList list;
  copy.bind(list);
  std::ostringstream out;
  out << "# cipg fig2 configuration (resolved)\n";
  for (const auto& [k, v] : list.ordered_values()) {
    const bool text = k == "policy";
    out << k << " = " << (text ? "\"" + v + "\"" : v) << '\n';
  }
  out << "\n[env_params]\n";
  for (const auto& [k, v] : find_environment("chain", "analytic").resolve(env_params))
    out << k << " = " << (k == "reward_timing" ? "\"" + v + "\"" : v) << '\n';
  return out.str();
}

std::vector<std::string> write_fig2(const fs::path& dir, const Fig2Params& params, const ParamMap& env_params,
                                    const Fig2Result& r) {
  require_folder_kind(dir, FolderKind::kFig2, "figure fig2");  // never into a run, sweep or reproduction
  ensure_writable_directory(dir, "output folder");
  // config.toml first: it marks the folder as Fig. 2's (core/output_folder.h) even if a later write fails
  write_file_atomic(dir / "config.toml", fig2_config_text(params, env_params));
  std::vector<std::string> warnings;
  std::ostringstream csv;
  csv << "samples";
  for (const auto& c : r.curves)
    csv << ',' << c.critic << "_theta_mean," << c.critic << "_theta_lo," << c.critic << "_theta_hi," << c.critic
        << "_rho_mean";
  csv << '\n';
  for (size_t i = 0; i < r.sample_counts.size(); ++i) {
    csv << r.sample_counts[i];
    for (const auto& c : r.curves)
      csv << ',' << format_double(c.theta_norm[i].mean) << ',' << format_double(c.theta_norm[i].low) << ','
          << format_double(c.theta_norm[i].high) << ',' << format_double(c.rho_norm[i].mean);
    csv << '\n';
  }
  write_file_atomic(dir / "norms.csv", csv.str());
  std::ostringstream cr;
  cr << "critic_a,critic_b,crossing_sample\n";
  for (const auto& c : r.crossings) cr << c.a << ',' << c.b << ',' << (c.sample < 0 ? "" : format_double(c.sample)) << '\n';
  write_file_atomic(dir / "crossings.csv", cr.str());

  Figure f;
  f.title = "Fig. 2: l2 norm of the critic weights, chain walk, " + std::to_string(params.runs) + " runs";
  f.xlabel = "number of samples";
  f.ylabel = "||theta||";
  f.feasible = std::make_pair(0.0, std::numeric_limits<double>::infinity());
  int fewest = params.runs;  // diverged runs (non-finite norms) are left out of their points
  for (const auto& c : r.curves)
    for (const MeanInterval& m : c.theta_norm) fewest = std::min(fewest, m.n);
  f.caption = band_caption(params.runs) + (fewest < params.runs ? "; " + std::to_string(fewest) + " where runs diverged" : "");
  f.paper_style = true;
  for (const auto& c : r.curves) {
    Series s;
    s.title = c.critic + " (xi " + format_double(c.xi) + ")";
    for (size_t i = 0; i < r.sample_counts.size(); ++i) {
      s.x.push_back(r.sample_counts[i]);
      s.y.push_back(c.theta_norm[i].mean);
      s.lo.push_back(c.theta_norm[i].low);
      s.hi.push_back(c.theta_norm[i].high);
    }
    f.series.push_back(std::move(s));
  }
  std::string error;
  if (!write_figure(f, dir / "fig2", &error)) warnings.push_back(error);
  return warnings;
}

}  // namespace cipg
