#pragma once
// `cipg reproduce`: the paper's whole experimental section (Fig. 2, Figs. 3-4 chain, 6-7 pendulum,
// 9-10 mountain car, Table I), ablations of the OPEN choices, figures and a REPORT.md that puts
// every headline number of the paper beside ours with a verdict.

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "core/params.h"
#include "paper/profile.h"

namespace cipg {

/// Options of one invocation.
struct ReproduceOptions {
  std::string profile = "paper";
  std::string backend = "analytic";  ///< "analytic", or "physics" (pendulum on Bullet, car on Box2D, beside analytic)
  std::filesystem::path out;
  int threads = 0;
  bool resume = false;
  bool force = false;  ///< start even when the budget estimate exceeds its bounds
  bool progress = true;
  unsigned long long seed = 1;
  std::string command_line;  ///< recorded in REPORT.md
  /// Renders videos of final policies into the output folder once every run is done; returns
  /// (title, path relative to the folder) for REPORT.md. Supplied by the executable (render/).
  std::function<std::vector<std::pair<std::string, std::string>>(const std::filesystem::path& out)> make_videos;
};

/// Runs the reproduction; returns the process exit code (0 complete, 130 interrupted).
int reproduce(const ReproduceOptions& options);

}  // namespace cipg
