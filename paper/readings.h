#pragma once
// The readings of the paper's unstated or garbled choices that change its headline results: the
// actor's step-size clock (Alg. 1 counts beta_t by sample; eq. 30 is garbled: by sample, by
// iteration, or by sample restarted at every iteration) and the evaluation policy (never stated). `cipg reproduce` runs the main experiments once per reading and REPORT.md
// gives every claim's number under each (docs/reading.md).

#include <string>
#include <vector>

#include "core/params.h"

namespace cipg {

/// One reading: parameter overrides applied to every main experiment.
struct Reading {
  std::string id;        ///< "as-written", "iteration-clock", ...
  std::string title;     ///< REPORT.md's column heading
  std::string settings;  ///< the overrides as "key = value, ..." ("defaults" for none)
  ParamMap params;
  bool physics = true;  ///< also run on the physics backends (false where its episodes are too long to afford)
};

/// The readings in REPORT.md's order; the first is the text as written (every OPEN choice at its default).
const std::vector<Reading>& paper_readings();
/// The ReportJob variant of a reading's experiments: "" for the first, "readings/<id>" otherwise.
std::string reading_variant(const Reading& reading);

}  // namespace cipg
