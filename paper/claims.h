#pragma once
// Internal to paper/: the paper's headline claims (docs/reproduction.md) as a table. Each claim is
// the paper's figure, its wording and its number, plus a check that reads our results from the
// report context and returns our number(s) and the verdict. REPORT.md lists the evaluated table.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "paper/report.h"

namespace cipg::report {

enum class Verdict { reproduced, not_reproduced, not_comparable };

/// What a check found.
struct ClaimOutcome {
  std::string ours;  ///< our number(s), as REPORT.md prints them
  Verdict verdict = Verdict::not_reproduced;
  std::string why_not_comparable;  ///< with Verdict::not_comparable
};
/// REPORT.md's verdict column: "reproduced", "not reproduced" or "not comparable (why)".
std::string verdict_text(const ClaimOutcome& outcome);

/// Reads the results; nullopt when the claim's experiments were not run (e.g. another backend).
using ClaimCheck = std::function<std::optional<ClaimOutcome>(const ReportContext&)>;

/// One claim of the paper.
struct Claim {
  std::string figure;  ///< "Fig. 6 [bullet]", "Table I [analytic]", ...
  std::string claim;   ///< what the paper says
  std::string paper;   ///< the paper's value
  ClaimCheck check;
};

/// The claim table, in the order of REPORT.md: Fig. 2, Figs. 3-4 (chain), Figs. 6-7 (pendulum)
/// per backend, Figs. 9-10 (mountain car) per backend, Table I per task and backend.
std::vector<Claim> paper_claims();

/// A claim with its outcome.
struct EvaluatedClaim {
  const Claim* claim;
  ClaimOutcome outcome;
};
/// Runs every check of `table`; claims whose experiments were not run are left out.
std::vector<EvaluatedClaim> evaluate_claims(const std::vector<Claim>& table, const ReportContext& ctx);

}  // namespace cipg::report
