#pragma once
// Internal to paper/: performance profiles (Agarwal et al. 2021) of the pendulum and the mountain
// car at the paper's iteration of each claim: for every threshold tau, the fraction of runs whose
// mean episode length is beyond tau, per algorithm and reading, with bootstrap bands.

#include <ostream>
#include <string>
#include <vector>

#include "paper/report.h"

namespace cipg::report {

/// Draws figures/profile-<task>[-<reading>] (PNG, SVG, PDF); returns warnings.
std::vector<std::string> write_performance_profiles(const ReportContext& ctx);
/// Writes REPORT.md's "## Performance profiles": the figures and, per reading, the fraction of runs
/// beyond the paper's number with its interval.
void write_profile_section(std::ostream& md, const ReportContext& ctx);

}  // namespace cipg::report
