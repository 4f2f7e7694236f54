#pragma once
// Internal to paper/: the paper's headline claims (docs/reproduction.md) as a table. Each claim is
// the paper's figure, its wording and its number, plus a check that reads our results from the
// report context and returns our number(s) and the verdict. REPORT.md lists the evaluated table.

#include <functional>
#include <optional>
#include <string>
#include <utility>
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

/// Reads the results of the main experiments of one reading (`variant`, paper/readings.h);
/// nullopt when the claim's experiments were not run there (e.g. another backend).
using ClaimCheck = std::function<std::optional<ClaimOutcome>(const ReportContext&, const std::string& variant)>;

/// One claim of the paper.
struct Claim {
  Claim(std::string figure_, std::string claim_, std::string paper_, ClaimCheck check_,
        bool reading_independent_ = false)
      : figure(std::move(figure_)),
        claim(std::move(claim_)),
        paper(std::move(paper_)),
        check(std::move(check_)),
        reading_independent(reading_independent_) {}
  std::string figure;  ///< "Fig. 6 [bullet]", "Table I [analytic]", ...
  std::string claim;   ///< what the paper says
  std::string paper;   ///< the paper's value
  ClaimCheck check;
  bool reading_independent = false;  ///< true where no reading's setting enters (Fig. 2: no actor, no evaluation)
  std::string task;                  ///< the task id the claim is about ("" for Fig. 2)
  std::string backend;               ///< the backend its experiments ran on ("" for Fig. 2)
};

/// The claim table, in the order of REPORT.md: Fig. 2, Figs. 3-4 (chain), Figs. 6-7 (pendulum)
/// per backend, Figs. 9-10 (mountain car) per backend, Table I per task and backend.
std::vector<Claim> paper_claims();

/// A claim with its outcome under each reading (paper_readings() order; nullopt = not run there).
struct EvaluatedClaim {
  const Claim* claim;
  std::vector<std::optional<ClaimOutcome>> outcomes;
};
/// Runs every check of `table` under every reading; claims run under no reading are left out.
std::vector<EvaluatedClaim> evaluate_claims(const std::vector<Claim>& table, const ReportContext& ctx);

}  // namespace cipg::report
