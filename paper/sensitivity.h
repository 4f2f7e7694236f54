#pragma once
// Internal to paper/: the sensitivity of the verdicts to the paper's OPEN settings. Each variant
// reruns one task's experiments with one OPEN setting changed, under one reading, and is judged by
// that task's claims with the same rules as the main experiments (paper/claims.h). Variants that
// change only the CIPG critics' or actor's settings rerun only CIPG-RRC and CIPG-FRRC and read
// c-PG and RLSTD-PG from their group's default (the same runs, seeds and scale), so every
// comparison stays paired.

#include <ostream>
#include <string>
#include <vector>

#include "core/params.h"
#include "paper/profile.h"
#include "paper/numbers.h"
#include "paper/report.h"

namespace cipg {

/// One OPEN setting varied around a reading.
struct SensitivityVariant {
  std::string id;       ///< folder under sensitivity/ and the ReportJob variant "sensitivity/<id>"
  std::string task;     ///< the task whose claims judge it
  std::string reading;  ///< the base reading (paper/readings.h) its settings are applied on top of
  std::string setting;  ///< "gamma", "critic_xi (CIPG)", ...
  std::string value;    ///< "0.95" ("default" for a group's default row)
  ParamMap params;      ///< applied after the reading's
  std::vector<std::string> algorithms;  ///< the algorithms it reruns; the others come from its group's default
  bool full_scale = false;  ///< the main protocol's runs and episodes (else the profile's sensitivity scale)
};

/// The variants `cipg reproduce` runs, grouped by (task, reading, scale): each reduced-scale group
/// starts with its default row ("default" value, every algorithm); full-scale groups compare with
/// the main experiments of their reading.
std::vector<SensitivityVariant> sensitivity_variants();

/// The ReportJob variant of a sensitivity row: "sensitivity/<id>".
std::string sensitivity_variant(const SensitivityVariant& v);

/// The variant whose experiments stand in for the algorithms `v` does not rerun, and that its rows
/// are compared with: its group's default row, or the main experiments of its reading.
std::string sensitivity_baseline(const SensitivityVariant& v);

/// Runs, evaluation episodes and iterations of `v`'s experiments under `profile`: the profile's
/// (full scale) or its sensitivity scale, and no more iterations than the task's claims read.
struct SensitivityScale {
  int runs, episodes, iterations;
};
SensitivityScale sensitivity_scale(const SensitivityVariant& v, const ReproduceProfile& profile);

namespace report {
/// Writes REPORT.md's "## Sensitivity to the OPEN settings": per task, the default and every
/// variant with the verdict of each of the task's claims and the counts.
void write_sensitivity(std::ostream& md, const ReportContext& ctx, GeneratedNumbers& numbers);
}  // namespace report

}  // namespace cipg
