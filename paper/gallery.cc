#include "paper/gallery.h"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "core/io.h"
#include "core/version.h"
#include "paper/claims.h"
#include "paper/counts.h"
#include "paper/readings.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using namespace report;

std::string html(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// "fig2" < "fig10": runs of digits compare by value
bool natural_less(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      const std::string da = a.substr(i, ie - i), db = b.substr(j, je - j);
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

// PNG files of a folder of ctx.out, as paths relative to ctx.out, in natural order
std::vector<std::string> figures_in(const fs::path& out, const std::string& folder) {
  std::vector<std::string> found;
  std::error_code ec;
  for (fs::directory_iterator it(out / folder, ec), end; !ec && it != end; it.increment(ec))
    if (it->path().extension() == ".png") found.push_back(folder + "/" + it->path().filename().string());
  std::sort(found.begin(), found.end(), natural_less);
  return found;
}

constexpr const char* kStyle = R"(body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:2em auto;max-width:78em;padding:0 1em;color:#1b1d22;line-height:1.4}
h1{font-size:1.6em;margin-bottom:.2em}h2{margin-top:1.6em;border-bottom:1px solid #ccd;padding-bottom:.2em}
.meta{color:#555a66;font-size:.92em}
table{border-collapse:collapse;font-size:.86em}th,td{border:1px solid #ccd;padding:.3em .5em;vertical-align:top;text-align:left}
th{background:#eef0f5}.reproduced{background:#e3f3e3}.inconclusive{background:#fdf3d6}.not{background:#fbe7e4}td.na{background:#f4f4f4;color:#555}
.grid{display:flex;flex-wrap:wrap;gap:1.2em}figure{margin:0;max-width:30em}figure img,figure video{width:100%;border:1px solid #dde}
figcaption{font-size:.88em;color:#444}
)";

// the CSS class of a verdict cell: one per state, so the page shows the three verdicts apart
const char* verdict_class(const std::optional<ClaimOutcome>& o) {
  if (!o) return "na";
  switch (o->verdict) {
    case Verdict::reproduced:
      return "reproduced";
    case Verdict::inconclusive:
      return "inconclusive";
    case Verdict::not_reproduced:
      return "not";
    case Verdict::not_comparable:
      break;
  }
  return "na";
}

void verdict_cell(std::ostream& page, const std::optional<ClaimOutcome>& o) {
  page << "<td class=\"" << verdict_class(o) << "\">";
  if (o)
    page << "<b>" << html(verdict_text(*o)) << "</b><br>" << html(outcome_text(*o));
  else
    page << "not run under this reading";
  page << "</td>";
}

void write_verdict_table(std::ostream& page, const ReportContext& ctx) {
  const auto& readings = paper_readings();
  const std::vector<Claim> table = paper_claims();
  std::vector<std::string> variants;
  for (const Reading& r : readings) variants.push_back(reading_variant(r));
  const std::vector<EvaluatedClaim> claims = evaluate_claims(table, ctx, variants);
  const ReadingCounts counts = count_readings(claims);
  page << "<h2 id=\"verdicts\">Verdicts</h2>\n<p>Each claim of the paper beside our value under every reading of "
          "the paper's unstated choices, decided by its 95% interval against the region that supports the claim: "
          "<span class=\"reproduced\">reproduced</span> (inside), <span class=\"inconclusive\">inconclusive</span> "
          "(straddling), <span class=\"not\">not reproduced</span> (outside). REPORT.md explains the readings and the "
          "rules.</p>\n<table>\n<tr><th>figure</th><th>paper's claim</th><th>paper</th><th>region (decides)</th>";
  for (const Reading& r : readings) page << "<th>" << html(r.title) << "</th>";
  page << "</tr>\n";
  for (const EvaluatedClaim& e : claims) {
    if (e.claim->kind != ClaimKind::learning_curve) continue;
    page << "<tr><td>" << html(e.claim->figure) << "</td><td>" << html(e.claim->claim) << "</td><td>"
         << html(e.claim->paper) << "</td><td>" << html(regions_text(*e.claim)) << "</td>";
    for (size_t r = 0; r < readings.size(); ++r) verdict_cell(page, e.outcomes[r]);
    page << "</tr>\n";
  }
  page << "<tr><th colspan=\"4\">reproduced / inconclusive / not reproduced (of comparable)</th>";
  for (size_t r = 0; r < readings.size(); ++r) {
    const VerdictCounts& c = counts.all[r];
    page << "<th>" << c.reproduced << " / " << c.inconclusive << " / " << c.not_reproduced << " of " << c.comparable()
         << "</th>";
  }
  page << "</tr>\n</table>\n<h3>Checks and diagnostics (reading-independent, counted apart)</h3>\n<table>\n"
          "<tr><th>figure</th><th>check</th><th>paper</th><th>region (decides)</th><th>verdict</th></tr>\n";
  for (const EvaluatedClaim& e : claims) {
    if (e.claim->kind == ClaimKind::learning_curve) continue;
    page << "<tr><td>" << html(e.claim->figure) << "</td><td>"
         << html((e.claim->kind == ClaimKind::diagnostic ? "diagnostic: " : "") + e.claim->claim) << "</td><td>"
         << html(e.claim->paper) << "</td><td>" << html(regions_text(*e.claim)) << "</td>";
    verdict_cell(page, e.outcomes[0]);
    page << "</tr>\n";
  }
  page << "</table>\n";
}

void write_figure(std::ostream& page, const fs::path& out, const std::string& png) {
  const std::string stem = fs::path(png).stem().string();
  const std::string svg = fs::path(png).replace_extension(".svg").string();
  std::error_code ec;
  const bool has_svg = fs::exists(out / svg, ec);
  page << "<figure>";
  if (has_svg) page << "<a href=\"" << html(svg) << "\">";
  page << "<img src=\"" << html(png) << "\" alt=\"" << html(stem) << "\">";
  if (has_svg) page << "</a>";
  page << "<figcaption>" << html(stem) << (has_svg ? " (click for the SVG)" : "") << "</figcaption></figure>\n";
}

}  // namespace

void write_gallery(const ReportContext& ctx) {
  std::ostringstream page;
  page << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>cipg reproduction ("
       << html(ctx.profile.name) << ")</title>\n<style>\n" << kStyle << "</style>\n</head>\n<body>\n";
  page << "<h1>Reproduction: CIPG with RRC/FRRC critics (Li &amp; Li, TNNLS)</h1>\n<p class=\"meta\">profile <b>"
       << html(ctx.profile.name) << "</b>, backend " << html(ctx.backend) << ", master seed " << ctx.seed << "; cipg "
       << html(version()) << ", commit " << html(git_commit()) << ". Numbers, intervals and every table: "
       << "<a href=\"REPORT.md\">REPORT.md</a>.</p>\n";
  page << "<p><a href=\"#verdicts\">Verdicts</a> · <a href=\"#figures\">Figures</a> · <a href=\"#videos\">Videos</a>"
          "</p>\n";
  write_verdict_table(page, ctx);

  page << "<h2 id=\"figures\">Figures</h2>\n<div class=\"grid\">\n";
  for (const char* folder : {"fig2", "figures"})
    for (const std::string& png : figures_in(ctx.out, folder)) write_figure(page, ctx.out, png);
  page << "</div>\n";

  page << "<h2 id=\"videos\">Videos</h2>\n";
  if (ctx.videos.empty()) {
    page << "<p>No videos were rendered (<code>--no-videos</code>, or no policy files).</p>\n";
  } else {
    page << "<p>One evaluation episode of run 0's final policy each (H.264 MP4).</p>\n<div class=\"grid\">\n";
    for (const auto& [title, path] : ctx.videos)
      page << "<figure><video src=\"" << html(path) << "\" controls loop muted playsinline preload=\"metadata\">"
           << "<a href=\"" << html(path) << "\">" << html(path) << "</a></video><figcaption>" << html(title)
           << "</figcaption></figure>\n";
    page << "</div>\n";
  }
  page << "</body>\n</html>\n";
  write_file_atomic(ctx.out / "index.html", page.str());
}

}  // namespace cipg
