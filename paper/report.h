#pragma once
// The reproduction's figures (the paper's Figs. 3-4, 6-7, 9-10) and REPORT.md: each headline
// claim of the paper (docs/reproduction.md) beside our figure with a verdict, Table I as measured
// here, the OPEN choices used, the ablations and every diverged run.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "experiments/experiment.h"
#include "paper/fig2.h"
#include "paper/profile.h"

namespace cipg {

/// One finished experiment of a reproduction.
struct ReportJob {
  std::string variant;  ///< "" for the paper's protocol, else the ablation id
  ExperimentSpec spec;
  std::filesystem::path dir;
  std::vector<RunResult> runs;
};

/// An ablation of OPEN choices: the same experiments with some parameters changed.
struct AblationVariant {
  std::string id;     ///< folder name
  std::string title;  ///< what changes
  std::string env;
  std::vector<std::string> algorithms;
  ParamMap env_params;
  ParamMap params;
  std::string baseline_reading;  ///< the reading (paper/readings.h) its rows compare with; "" = as written
};

/// The ablations `cipg reproduce` runs (the chain's reward timing and the literal FRRC weight). The
/// step-size clock and the evaluation policy are readings (paper/readings.h), run at full scale beside
/// the main experiments; the OPEN settings that move claims are varied in the sensitivity section
/// (paper/sensitivity.h).
std::vector<AblationVariant> ablation_variants();

/// The paper's four algorithms in its order of presentation: c-pg, rlstd-pg, cipg-rrc, cipg-frrc.
std::vector<std::string> paper_algorithms();

/// Everything the report needs.
struct ReportContext {
  std::string command_line;       ///< the invocation, recorded in REPORT.md
  std::string backend;            ///< "analytic" or "physics"
  unsigned long long seed = 1;    ///< master seed
  ReproduceProfile profile;
  std::filesystem::path out;
  const Fig2Result* fig2 = nullptr;
  Fig2Params fig2_params;
  const std::vector<ReportJob>* jobs = nullptr;
  double wall_seconds = 0;
  size_t computed = 0, reused = 0;
  std::vector<std::string> warnings;
  std::vector<std::pair<std::string, std::string>> videos;  ///< (title, relative path)
  int threads = 0;                ///< worker threads for the report's own bootstrap (0 = all cores)
  /// Variants that did not rerun every algorithm read the missing ones from another variant
  /// (sensitivity rows that change only CIPG's settings: paper/sensitivity.h).
  std::map<std::string, std::string> fallback;
  /// A bootstrap resample of the runs: per run count, the run indices to read (paper/counts.h);
  /// nullptr = every run in order.
  const std::map<size_t, std::vector<int>>* resample = nullptr;
};

/// Draws figures/fig3, fig4-*, fig6, fig7, fig9, fig10 (PNG and SVG); returns warnings.
std::vector<std::string> write_paper_figures(const ReportContext& ctx);
/// Writes REPORT.md, numbers.md (every quotable number under a stable key: paper/numbers.h) and
/// table1.csv into ctx.out.
void write_report(const ReportContext& ctx);

}  // namespace cipg
