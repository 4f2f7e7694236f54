#include "experiments/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/io.h"
#include "core/params.h"
#include "experiments/stats.h"

extern char** environ;

namespace cipg {
namespace fs = std::filesystem;

namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};
// gnuplot's filled circle, square, triangle, inverted triangle, diamond, then open circle, square, triangle
const int kMarkers[] = {7, 5, 9, 11, 13, 6, 4, 8};
constexpr size_t kDashTypes = 5;  // solid, dashed, dotted, dash-dot, dash-dot-dot

// Text for gnuplot, as a single-quoted string: gnuplot substitutes nothing inside one (no
// `command`, no @macro; only '' stands for '), so user-named text reaches it as plain text. A
// control character cannot sit inside a line of the script: in a label it becomes a space.
std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'') out += "''";
    else out += u < 0x20 || u == 0x7f ? ' ' : c;
  }
  return out + "'";
}

// A file name for gnuplot, as a string expression that spells it exactly: single-quoted pieces,
// with a control character (a newline in a name) as a double-quoted octal escape between them
// ('a' . "\012" . 'b'); a double-quoted escape holds no backtick, so nothing is substituted.
std::string quote_name(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\'') {
      out += "''";
    } else if (u < 0x20 || u == 0x7f) {
      char esc[16];
      std::snprintf(esc, sizeof esc, "' . \"\\%03o\" . '", static_cast<unsigned>(u));
      out += esc;
    } else {
      out += c;
    }
  }
  return out + "'";
}

// A legend position, checked to be gnuplot's words for one ("top left", "bottom center"): it is
// written into the script as keywords, so nothing else may pass.
const std::string& key_position(const std::string& key) {
  std::istringstream words(key);
  bool any = false;
  for (std::string w; words >> w; any = true)
    if (w != "top" && w != "bottom" && w != "left" && w != "right" && w != "center")
      throw std::invalid_argument("figure legend position '" + key + "' is invalid; expected words of top, bottom, left, right, center");
  if (!any) throw std::invalid_argument("figure legend position is empty");
  return key;
}

std::string num(double x) { return std::isfinite(x) ? format_double(x) : "NaN"; }

// Runs `gnuplot -e defines ./script` inside `folder` (so the script and every file it names are
// relative to it: no path of the user's reaches gnuplot's command line); gnuplot's standard error
// goes to `log` (a regular file of the folder, never a link's target). Returns gnuplot's exit
// status, or -1 if it could not be started.
int run_gnuplot(const std::string& defines, const fs::path& folder, const std::string& script, const fs::path& log) {
  const int log_fd = open_regular_file(log, O_WRONLY | O_CREAT | O_TRUNC, "gnuplot log");
  const std::string script_arg = "./" + script;  // "./": a name starting with '-' is no option
  std::vector<char> arg0 = {'g', 'n', 'u', 'p', 'l', 'o', 't', '\0'}, arg1 = {'-', 'e', '\0'};
  std::vector<char> arg2(defines.begin(), defines.end()), arg3(script_arg.begin(), script_arg.end());
  arg2.push_back('\0');
  arg3.push_back('\0');
  char* argv[] = {arg0.data(), arg1.data(), arg2.data(), arg3.data(), nullptr};
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addchdir_np(&actions, folder.c_str());
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(log_fd);
  if (rc != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The first warning in gnuplot's log that may mean a figure lacks something (a file it could not
// open, data it skipped), or "": a warning is a failure, except gnuplot widening an empty axis range
// (a single iteration, a constant curve), which changes no drawn value.
std::string gnuplot_warning(const fs::path& log) {
  std::error_code ec;
  if (fs::file_size(log, ec) == 0 || ec) return "";
  std::istringstream lines(read_file(log, "gnuplot log"));
  for (std::string line; std::getline(lines, line);) {
    std::string lower = line;
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const size_t at = lower.find("warning:");
    if (at == std::string::npos) continue;
    const std::string what = lower.substr(at + 8);
    const size_t empty = what.find("empty ");
    if (empty != std::string::npos && what.find(" range", empty) != std::string::npos) continue;
    return line.substr(at);
  }
  return "";
}

// The images gnuplot draws into temporary siblings of their final paths; removed unless kept.
struct DrawnImages {
  std::vector<fs::path> finals, temps;
  ~DrawnImages() {
    for (const fs::path& t : temps) {
      std::error_code ec;
      fs::remove(t, ec);
    }
  }
  // a temporary named like core/io.h's (".NAME.tmp.PID.N"), so remove_stale_temporaries takes it
  // after kill -9; created here (O_EXCL: never an existing file or a link's target), so gnuplot
  // writes into a regular file of ours
  void add(const fs::path& final_path) {
    static std::atomic<unsigned> counter{0};
    for (;;) {
      const fs::path temp = final_path.parent_path() / ("." + final_path.filename().string() + ".tmp." +
                                                        std::to_string(::getpid()) + "." +
                                                        std::to_string(1000000000u + counter++));
      const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
      if (fd < 0 && errno == EEXIST) continue;
      if (fd < 0) throw OutputError("cannot write '" + temp.string() + "': " + error_reason(errno));
      ::close(fd);
      finals.push_back(final_path);
      temps.push_back(temp);
      return;
    }
  }
};

// cairo stamps a PDF with the time it was drawn (/CreationDate (D:20261217141705Z)); a fixed date of
// the same length keeps the file reproducible and its cross-reference offsets valid.
void fix_pdf_dates(std::string& pdf) {
  for (const char* key : {"/CreationDate (D:", "/ModDate (D:"}) {
    const std::string k = key, fixed = "19700101000000";
    for (size_t at = pdf.find(k); at != std::string::npos; at = pdf.find(k, at + 1))
      for (size_t i = at + k.size(), j = 0; i < pdf.size() && pdf[i] >= '0' && pdf[i] <= '9'; ++i, ++j)
        pdf[i] = j < fixed.size() ? fixed[j] : '0';
  }
}

// The series as drawn: clipped to the feasible range, band lows on a log axis kept positive.
std::vector<Series> drawn_series(const Figure& figure) {
  std::vector<Series> out = figure.series;
  for (Series& ser : out)  // a band shorter than its curve is the curve beyond its end
    for (auto* v : {&ser.lo, &ser.hi})
      for (size_t i = v->size(); !v->empty() && i < ser.x.size(); ++i) v->push_back(ser.y[i]);
  if (figure.feasible) {
    const auto [a, b] = *figure.feasible;
    for (Series& ser : out)
      for (auto* v : {&ser.y, &ser.lo, &ser.hi})
        for (double& e : *v)
          if (std::isfinite(e)) e = std::clamp(e, a, b);
  }
  if (figure.log_y) {
    double floor = std::numeric_limits<double>::infinity();
    for (const Series& ser : out)
      for (const auto* v : {&ser.y, &ser.lo, &ser.hi})
        for (double e : *v)
          if (std::isfinite(e) && e > 0) floor = std::min(floor, e);
    if (std::isfinite(floor))
      for (Series& ser : out)
        for (auto* v : {&ser.lo, &ser.hi})
          for (double& e : *v)
            if (std::isfinite(e) && e <= 0) e = floor;
  }
  return out;
}

// The corner of the plot whose legend-sized box covers the fewest drawn values (curves and bands,
// sampled at and between the points): where a paper-style legend hides the least.
std::string emptiest_corner(const Figure& figure, const std::vector<Series>& drawn) {
  const auto scale_y = [&](double v) { return figure.log_y ? (v > 0 ? std::log10(v) : std::nan("")) : v; };
  const auto scale_x = [&](double v) { return figure.log_x ? (v > 0 ? std::log10(v) : std::nan("")) : v; };
  std::vector<std::pair<double, double>> points;
  for (const Series& ser : drawn)
    for (const auto* v : {&ser.y, &ser.lo, &ser.hi})
      for (size_t i = 0; i < v->size() && i < ser.x.size(); ++i)
        for (double t : {0.0, 0.25, 0.5, 0.75}) {
          if (t > 0 && i + 1 >= v->size()) break;
          const size_t j = t > 0 ? i + 1 : i;
          const double x = (1 - t) * scale_x(ser.x[i]) + t * scale_x(ser.x[j]);
          const double y = (1 - t) * scale_y((*v)[i]) + t * scale_y((*v)[j]);
          if (std::isfinite(x) && std::isfinite(y)) points.emplace_back(x, y);
        }
  if (points.empty()) return "top right";
  double x0 = points[0].first, x1 = x0, y0 = points[0].second, y1 = y0;
  for (const auto& [x, y] : points) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  }
  if (figure.y_range) {
    y0 = scale_y(figure.y_range->first);
    y1 = scale_y(figure.y_range->second);
  }
  const double width = 0.4, height = std::min(0.6, 0.08 * static_cast<double>(figure.series.size()) + 0.06);
  std::string best;
  size_t fewest = std::numeric_limits<size_t>::max();
  for (const char* corner : {"top right", "top left", "bottom right", "bottom left"}) {
    const bool top = corner[0] == 't', right = std::string(corner).find("right") != std::string::npos;
    size_t covered = 0;
    for (const auto& [x, y] : points) {
      const double u = x1 > x0 ? (x - x0) / (x1 - x0) : 0.5, w = y1 > y0 ? (y - y0) / (y1 - y0) : 0.5;
      covered += (right ? u >= 1 - width : u <= width) && (top ? w >= 1 - height : w <= height);
    }
    if (covered < fewest) {
      fewest = covered;
      best = corner;
    }
  }
  return best;
}

}  // namespace

std::string band_caption(int runs, const std::string& statistic) {
  return "shaded: 95% bootstrap CI of the " + statistic + " over " + std::to_string(runs) + (runs == 1 ? " run" : " runs") +
         " (" + std::to_string(kBootstrapResamples) + " resamples)";
}

bool write_figure(const Figure& figure, const fs::path& stem, std::string* error) {
  bool drawable = false;  // gnuplot fails on a plot without one finite point: say so instead
  for (const Series& ser : figure.series)
    for (size_t i = 0; i < ser.x.size() && i < ser.y.size() && !drawable; ++i)
      drawable = std::isfinite(ser.x[i]) && std::isfinite(ser.y[i]);
  if (!drawable) {
    if (error) *error = "figure " + stem.string() + " not drawn: it has no finite value";
    return false;
  }
  const fs::path folder = stem.parent_path().empty() ? fs::path(".") : stem.parent_path();
  ensure_writable_directory(folder, "figure folder");
  remove_stale_temporaries(folder);  // images of a killed gnuplot run (kill -9 leaves them)
  const fs::path dat = fs::path(stem.string() + ".dat"), gp = fs::path(stem.string() + ".gp");
  const std::vector<Series> drawn = drawn_series(figure);
  std::ostringstream data;
  for (const Series& ser : drawn) {
    std::string title = ser.title;  // a comment line: a newline in a title would start a data line
    for (char& c : title) c = static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? ' ' : c;
    data << "# " << title << "\n# x y lo hi\n";
    for (size_t i = 0; i < ser.x.size(); ++i) {
      const double lo = i < ser.lo.size() ? ser.lo[i] : ser.y[i];
      const double hi = i < ser.hi.size() ? ser.hi[i] : ser.y[i];
      data << num(ser.x[i]) << ' ' << num(ser.y[i]) << ' ' << num(lo) << ' ' << num(hi) << '\n';
    }
    data << "\n\n";
  }
  write_file_atomic(dat, data.str());

  std::ostringstream body;
  body << "set title " << quote(figure.title) << " noenhanced\nset xlabel " << quote(figure.xlabel)
       << " noenhanced\nset ylabel " << quote(figure.ylabel) << " noenhanced\n"
       << "set grid lc rgb '#dddddd'\nset key outside right top noenhanced\nset border lw 1\n"
       << "set datafile missing 'NaN'\n";
  if (!figure.caption.empty())
    body << "set bmargin 5\nset label 1 " << quote(figure.caption)
         << " at screen 0.5, screen 0.025 center noenhanced font ',9' tc rgb '#444444'\n";
  if (figure.log_y) body << "set logscale y\n";
  if (figure.log_x) body << "set logscale x\n";
  if (!figure.x_tics.empty()) {
    body << "set xtics (";
    for (size_t i = 0; i < figure.x_tics.size(); ++i)
      body << (i ? ", " : "") << quote(figure.x_tics[i].second) << " " << num(figure.x_tics[i].first);
    body << ") noenhanced\nset offsets 0.5, 0.5, 0, 0\n";
  } else {
    bool points = false;
    for (const Series& ser : figure.series) points = points || ser.style != Series::Style::kBand;
    if (points) body << "set offsets graph 0.05, graph 0.05, 0, 0\n";  // keep end points off the border
  }
  if (figure.y_range) body << "set yrange [" << num(figure.y_range->first) << ":" << num(figure.y_range->second) << "]\n";
  std::vector<std::string> items;
  const std::string datq = "datafile";  // set at the top of the script
  const auto color = [](size_t s) { return std::string(kPalette[s % (sizeof kPalette / sizeof kPalette[0])]); };
  // a curve or band without one finite point is left out (gnuplot would skip it with a warning)
  const auto has_points = [](const Series& ser) {
    for (size_t i = 0; i < ser.x.size() && i < ser.y.size(); ++i)
      if (std::isfinite(ser.x[i]) && std::isfinite(ser.y[i])) return true;
    return false;
  };
  const auto has_band = [](const Series& ser) {
    for (size_t i = 0; i < ser.x.size() && i < ser.lo.size() && i < ser.hi.size(); ++i)
      if (std::isfinite(ser.x[i]) && std::isfinite(ser.lo[i]) && std::isfinite(ser.hi[i])) return true;
    return false;
  };
  for (size_t s = 0; s < drawn.size(); ++s)  // every band under every curve
    if (drawn[s].style == Series::Style::kBand && !drawn[s].lo.empty() && has_band(drawn[s]))
      items.push_back(datq + " index " + std::to_string(s) +
                      " using 1:3:4 with filledcurves fs transparent solid 0.18 noborder lc rgb '" + color(s) + "' notitle");
  for (size_t s = 0; s < drawn.size(); ++s) {
    const Series& ser = drawn[s];
    if (!has_points(ser)) continue;
    const std::string index = datq + " index " + std::to_string(s);
    const std::string dash = " dt " + std::to_string(s % kDashTypes + 1);
    const std::string marker = " pt " + std::to_string(kMarkers[s % (sizeof kMarkers / sizeof kMarkers[0])]);
    const std::string lc = " lc rgb '" + color(s) + "'";
    if (ser.style != Series::Style::kBand) {
      if (ser.style == Series::Style::kErrorBars) items.push_back(index + " using 1:2 with lines lw 2" + dash + lc + " notitle");
      items.push_back(index + " using 1:2:3:4 with yerrorbars" + marker + " ps 0.8 lw 1.5" + lc + " title " + quote(ser.title));
      continue;
    }
    // about a dozen markers on a long curve, one per point on a short one
    const size_t every = ser.x.size() > 24 ? ser.x.size() / 12 : 1;
    items.push_back(index + " using 1:2 with linespoints lw 2" + dash + marker + " ps 0.7 pi " + std::to_string(every) + lc +
                    " title " + quote(ser.title));
  }
  body << "plot ";
  for (size_t i = 0; i < items.size(); ++i) body << (i ? ", \\\n     " : "") << items[i];
  body << "\n";

  DrawnImages images;
  const std::string name = stem.filename().string();
  const std::vector<std::string> kinds = figure.paper_style ? std::vector<std::string>{"png", "svg", "pdf"}
                                                             : std::vector<std::string>{"png", "svg"};
  std::ostringstream script, defines;
  // every name in the script is relative to its folder, where gnuplot runs (run_gnuplot)
  script << "# gnuplot script written by cipg; run it in this folder to redraw: gnuplot " << quote(gp.filename().string())
         << "\ndatafile = " << quote_name(dat.filename().string()) << "\n";
  for (const std::string& kind : kinds) {
    images.add(fs::path(stem.string() + "." + kind));
    script << "if (!exists(\"out_" << kind << "\")) out_" << kind << " = " << quote_name(name + "." + kind) << "\n";
    defines << "out_" << kind << " = " << quote_name(images.temps.back().filename().string()) << "; ";
  }
  script << "set terminal pngcairo size 900,560 font 'Sans,11'\nset output out_png\n" << body.str()
         << "set terminal svg size 900,560 font 'Sans,11' dynamic\nset output out_svg\nreplot\n";
  if (figure.paper_style)
    script << "# paper style: no title, the legend inside the plot\n"
           << "set terminal pdfcairo size 5in,3.2in font 'Sans,9'\nset output out_pdf\nunset title\n"
           << "set key inside " << (figure.paper_key.empty() ? emptiest_corner(figure, drawn) : key_position(figure.paper_key))
           << " opaque box noenhanced\nreplot\n";
  script << "unset output\n";
  write_file_atomic(gp, script.str());
  const fs::path log = fs::path(stem.string() + ".log");
  const int rc = run_gnuplot(defines.str(), folder, gp.filename().string(), log);
  std::string empty;
  for (const fs::path& t : images.temps) {
    std::error_code ec;
    if (rc == 0 && empty.empty() && (!fs::is_regular_file(t, ec) || fs::file_size(t, ec) == 0 || ec))
      empty = t.filename().string();
  }
  const std::string warning = rc == 0 ? gnuplot_warning(log) : std::string();
  if (rc != 0 || !empty.empty() || !warning.empty()) {
    std::error_code ec;
    const bool log_kept = fs::file_size(log, ec) > 0 && !ec;
    if (!log_kept) fs::remove(log, ec);  // an empty log (gnuplot said nothing, or the disk is full) helps no one
    if (error)
      *error = rc < 0    ? "gnuplot is not installed (apt-get install gnuplot-nox); figure data and script kept at " + gp.string()
               : rc != 0 ? "gnuplot failed on " + gp.string() +
                               (log_kept ? " (see " + log.string() + ")" : std::string(" without a message (a full disk?)"))
               : !empty.empty() ? "gnuplot wrote an empty image for " + gp.string() + " (" + empty + "; a full disk?)"
                                : "gnuplot warned on " + gp.string() + ": " + warning + " (see " + log.string() +
                                      "); the figure may lack a curve or band, so it was not installed";
    return false;
  }
  for (size_t i = 0; i < images.temps.size(); ++i) {
    std::string content = read_file(images.temps[i], "figure image");
    if (images.finals[i].extension() == ".pdf") fix_pdf_dates(content);
    write_file_atomic(images.finals[i], content);
  }
  std::error_code ec;
  fs::remove(log, ec);
  return true;
}

}  // namespace cipg
