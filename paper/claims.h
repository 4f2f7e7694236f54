#pragma once
// Internal to paper/: the paper's headline claims (docs/reproduction.md) as a table. Each claim is
// the paper's figure, its wording and its number, the statistic we form from our runs with the
// region of values that supports the claim (paper/verdict.h), and a check that reads our results
// from the report context, judges each statistic's interval against its region and returns the
// three-way verdict. REPORT.md prints the regions beside the claims from this same table.
//
// Three kinds: learning-curve claims (they depend on how the paper is read: REPORT.md counts them
// per reading), checks (reading-independent: Fig. 2's norms, Table I's costs; kept and counted
// apart, since they follow from the algebra or the complexity) and diagnostics (shown, never
// counted: the literal FRRC weight, which cannot cross by construction).

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "paper/report.h"
#include "paper/verdict.h"

namespace cipg::report {

/// One statistic of a claim's outcome with its interval and the region it is judged against.
struct ClaimPart {
  std::string label;  ///< "cipg-rrc: mean MSE after 4"
  MeanInterval value;
  Region region;
  Verdict verdict = Verdict::not_comparable;
};

/// What a check found.
struct ClaimOutcome {
  std::vector<ClaimPart> parts;    ///< every statistic that decided
  std::string notes;               ///< further numbers that did not decide (IQM, P(improvement))
  Verdict verdict = Verdict::not_comparable;
  std::string why_not_comparable;  ///< with Verdict::not_comparable
};
/// Our numbers as REPORT.md prints them: every part "label value [low, high]", then the notes.
std::string outcome_text(const ClaimOutcome& outcome);
/// REPORT.md's verdict cell: "reproduced", "inconclusive", "not reproduced" or "not comparable (why)".
std::string verdict_text(const ClaimOutcome& outcome);

enum class ClaimKind { learning_curve, check, diagnostic };

/// The statistic a claim forms and the region of its values that supports the claim.
struct ClaimRegion {
  std::string statistic;  ///< "mean MSE after 4 iterations (each LS-based algorithm)"
  Region region;
};

struct Claim;
/// Reads the results of the main experiments of one reading (`variant`, paper/readings.h) or of a
/// sensitivity variant; nullopt when the claim's experiments were not run there.
using ClaimCheck =
    std::function<std::optional<ClaimOutcome>(const ReportContext&, const std::string& variant, const Claim&)>;

/// One claim of the paper.
struct Claim {
  Claim(std::string id_, std::string figure_, std::string claim_, std::string paper_, ClaimKind kind_,
        std::vector<ClaimRegion> regions_, std::string rule_, ClaimCheck check_)
      : id(std::move(id_)),
        figure(std::move(figure_)),
        claim(std::move(claim_)),
        paper(std::move(paper_)),
        kind(kind_),
        regions(std::move(regions_)),
        rule(std::move(rule_)),
        check(std::move(check_)) {}
  std::string id;      ///< stable key ("fig3-ls-mse-4", "fig6-rrc-steps-30-bullet"): numbers.md, sensitivity
  std::string figure;  ///< "Fig. 6 [bullet]", "Table I [analytic]", ...
  std::string claim;   ///< what the paper says
  std::string paper;   ///< the paper's value
  ClaimKind kind = ClaimKind::learning_curve;
  std::vector<ClaimRegion> regions;  ///< printed beside the claim; the check judges against exactly these
  std::string rule;                  ///< how the parts combine, when not "every statistic in its region"
  ClaimCheck check;
  std::string task;     ///< the task id the claim is about ("" for Fig. 2)
  std::string backend;  ///< the backend its experiments ran on ("" for Fig. 2)
  int last_iteration = 0;  ///< the latest iteration its check reads (0: none)
};

/// The claim table, in the order of REPORT.md: Fig. 2 (checks and the diagnostic), Figs. 3-4
/// (chain), Figs. 6-7 (pendulum) per backend, Figs. 9-10 (mountain car) per backend, Table I per
/// task and backend (checks).
std::vector<Claim> paper_claims();

/// "statistic region; statistic region" of a claim (REPORT.md's region column).
std::string regions_text(const Claim& claim);

/// A claim with its outcome under each variant asked for (nullopt = not run there).
struct EvaluatedClaim {
  const Claim* claim;
  std::vector<std::optional<ClaimOutcome>> outcomes;
};
/// Runs every check of `table` under every variant of `variants` ("" = as written); claims run
/// under none are left out.
std::vector<EvaluatedClaim> evaluate_claims(const std::vector<Claim>& table, const ReportContext& ctx,
                                            const std::vector<std::string>& variants);

}  // namespace cipg::report
