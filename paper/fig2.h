#pragma once
// The paper's Fig. 2 (Sec. V.A): policy evaluation of a fixed policy on the chain walk from i.i.d.
// samples, tracking the l2 norm of each critic's value weights as samples accumulate. Every
// critic of a run consumes the same sample stream (common random numbers).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "algorithms/features.h"
#include "core/params.h"
#include "experiments/stats.h"
#include "tasks/task.h"

namespace cipg {

/// Parameters of the Fig. 2 experiment; defaults are the paper's.
struct Fig2Params {
  enum class Policy { kUniform, kOptimal };
  int samples = 5000;          ///< [paper]
  int runs = 20;               ///< [paper]
  unsigned long long seed = 1;
  int record_every = 10;       ///< norm recorded every this many samples
  Policy policy = Policy::kUniform;  ///< not stated by the paper [choice: uniform]
  double gamma = 0.9;          ///< [paper]
  double rlstd_xi = 0.2;       ///< [paper]
  double rc_xi = 0.2;          ///< [paper]
  double rrc_xi = 1e-4;        ///< [paper]
  double frrc_xi = 1e-4;       ///< [paper]; FRRC is run with both weights (2n xi and literal xi)
  FeatureLayout features = find_task("chain").features;  ///< the chain task's layout (chain_sigma)

  /// Registers the fields for listing, validation and assignment.
  void bind(ParamList& p);
};

/// One critic's curve: ||theta|| (and ||rho||) mean and 95% interval per recorded sample count.
struct NormCurve {
  std::string critic;  ///< "rlstd", "rc", "rrc", "frrc" (weight 2n xi), "frrc-literal" (weight xi)
  double xi = 0;
  std::vector<MeanInterval> theta_norm, rho_norm;
  std::vector<std::vector<double>> theta_runs;  ///< ||theta|| per run (outer) and recorded sample count (inner); NaN after a fault
  int diverged_runs = 0;
};

/// Where two mean curves cross (first sign change of their difference, linearly interpolated).
struct Crossing {
  std::string a, b;
  double sample = -1;  ///< -1 if they never cross
};

/// Results of Fig. 2.
struct Fig2Result {
  std::vector<int> sample_counts;
  std::vector<NormCurve> curves;
  std::vector<Crossing> crossings;

  /// The curve of `critic`; throws std::out_of_range if absent.
  const NormCurve& curve(const std::string& critic) const;
};

/// Runs the experiment (runs in parallel on `threads`, results independent of it);
/// `on_run(finished)` (thread-safe, may be empty) is called as each run ends, for progress.
Fig2Result run_fig2(const Fig2Params& params, const ParamMap& env_params, int threads,
                    const std::function<void(int)>& on_run = {});

/// Writes config.toml, norms.csv, crossings.csv and fig2.{dat,gp,png,svg} into `dir`; returns warnings.
std::vector<std::string> write_fig2(const std::filesystem::path& dir, const Fig2Params& params,
                                    const ParamMap& env_params, const Fig2Result& result);

/// The configuration text that identifies a Fig. 2 result (for --resume).
std::string fig2_config_text(const Fig2Params& params, const ParamMap& env_params);

}  // namespace cipg
