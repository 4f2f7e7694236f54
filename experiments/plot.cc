#include "experiments/plot.h"

#include <fcntl.h>
#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cmath>
#include <sstream>

#include "core/io.h"
#include "core/params.h"

extern char** environ;

namespace cipg {
namespace fs = std::filesystem;

namespace {

const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string num(double x) { return std::isfinite(x) ? format_double(x) : "NaN"; }

int run_gnuplot(const fs::path& script, const fs::path& log) {
  const std::string path = script.string();
  char arg0[] = "gnuplot";
  std::vector<char> arg1(path.begin(), path.end());
  arg1.push_back('\0');
  char* argv[] = {arg0, arg1.data(), nullptr};
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

bool write_figure(const Figure& figure, const fs::path& stem, std::string* error) {
  ensure_writable_directory(stem.parent_path().empty() ? fs::path(".") : stem.parent_path(), "figure folder");
  const fs::path dat = fs::path(stem.string() + ".dat"), gp = fs::path(stem.string() + ".gp");
  std::ostringstream data;
  for (size_t s = 0; s < figure.series.size(); ++s) {
    const Series& ser = figure.series[s];
    data << "# " << ser.title << "\n# x y lo hi\n";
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
  body << "plot ";
  const std::string datq = quote(dat.filename().string());
  for (size_t s = 0; s < figure.series.size(); ++s) {
    const Series& ser = figure.series[s];
    const char* color = kPalette[s % (sizeof kPalette / sizeof kPalette[0])];
    if (s) body << ", \\\n     ";
    if (ser.style != Series::Style::kBand) {
      if (ser.style == Series::Style::kErrorBars)
        body << datq << " index " << s << " using 1:2 with lines lw 2 lc rgb '" << color << "' notitle, \\\n     ";
      body << datq << " index " << s << " using 1:2:3:4 with yerrorbars pt 7 ps 0.8 lw 1.5 lc rgb '" << color
           << "' title " << quote(ser.title);
      continue;
    }
    if (!ser.lo.empty())
      body << datq << " index " << s << " using 1:3:4 with filledcurves fs transparent solid 0.18 noborder lc rgb '"
           << color << "' notitle, \\\n     ";
    body << datq << " index " << s << " using 1:2 with " << (ser.x.size() > 60 ? "lines lw 2" : "linespoints lw 2 pt 7 ps 0.6")
         << " lc rgb '" << color << "' title " << quote(ser.title);
  }
  body << "\n";
  std::ostringstream script;
  script << "# gnuplot script written by cipg; run `gnuplot " << gp.filename().string()
         << "` in this folder to redraw\ncd " << quote(fs::absolute(stem).parent_path().string()) << "\n"
         << "set terminal pngcairo size 900,560 font 'Sans,11'\nset output " << quote(stem.filename().string() + ".png")
         << "\n"
         << body.str() << "set terminal svg size 900,560 font 'Sans,11' dynamic\nset output "
         << quote(stem.filename().string() + ".svg") << "\nreplot\nunset output\n";
  write_file_atomic(gp, script.str());
  const fs::path log = fs::path(stem.string() + ".log");
  const int rc = run_gnuplot(gp, log);
  if (rc != 0) {
    if (error)
      *error = rc < 0 ? "gnuplot is not installed (apt-get install gnuplot-nox); figure data and script kept at " + gp.string()
                      : "gnuplot failed on " + gp.string() + " (see " + log.string() + ")";
    return false;
  }
  std::error_code ec;
  fs::remove(log, ec);
  return true;
}

}  // namespace cipg
