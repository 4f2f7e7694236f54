#pragma once
// Internal to paper/: REPORT.md's section on the ablations of the OPEN choices.

#include <ostream>

#include "paper/report.h"

namespace cipg::report {

/// Writes "## Ablations of the OPEN choices" (chain, pendulum and mountain-car tables: each
/// variant beside the main experiments' baseline rows).
void write_ablation_tables(std::ostream& md, const ReportContext& ctx);

}  // namespace cipg::report
