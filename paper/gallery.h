#pragma once
// index.html of a reproduction: the figures, the videos and the verdict table on one page that a
// browser opens straight from the folder (relative links only, no script, stylesheet or font
// fetched from anywhere).

#include "paper/report.h"

namespace cipg {

/// Writes ctx.out/index.html beside REPORT.md: every PNG figure under fig2/ and figures/ (linked to
/// its SVG), ctx.videos as HTML5 video elements, and the claims with their verdict under each reading.
void write_gallery(const ReportContext& ctx);

}  // namespace cipg
