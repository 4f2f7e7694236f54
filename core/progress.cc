#include "core/progress.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.h"

namespace cipg {

ProgressOptions progress_options(bool enabled) {
  ProgressOptions o;
  o.enabled = enabled;
  if (const char* text = std::getenv("CIPG_PROGRESS_SECONDS")) {
    char* end = nullptr;
    const double s = std::strtod(text, &end);
    require_input(end != text && *end == '\0' && s > 0 && s < 1e6,
                  std::string("environment variable CIPG_PROGRESS_SECONDS='") + text +
                      "' is invalid; expected the seconds between progress lines off a terminal, a number in (0, "
                      "1000000), or leave it unset for 5");
    o.interval_seconds = s;
  }
  return o;
}

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

Progress::Progress(std::string label, long long total, std::string unit, const ProgressOptions& options)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      options_(options),
      terminal_(options.terminal >= 0 ? options.terminal == 1 : isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_print_(start_) {
  std::lock_guard<std::mutex> g(mutex_);
  if (options_.enabled) print(false);  // the phase has started: its first line
}

Progress::~Progress() {
  try {
    finish();
  } catch (...) {  // printing progress must never turn into an error
  }
}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(long long done, const std::string& detail, double fraction) {
  std::lock_guard<std::mutex> g(mutex_);
  done_ = done;
  fraction_ = fraction >= 0 ? fraction : total_ > 0 ? static_cast<double>(done) / static_cast<double>(total_) : 0;
  detail_ = detail;
  if (!options_.enabled || finished_) return;
  if (total_ > 0 && done_ >= total_) return;  // all done: the final line (finish) follows
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (since >= (terminal_ ? 0.1 : options_.interval_seconds)) print(false);
}

void Progress::set_total(long long total) {
  std::lock_guard<std::mutex> g(mutex_);
  total_ = total;
}

void Progress::finish(const std::string& summary) {
  std::lock_guard<std::mutex> g(mutex_);
  if (finished_) return;
  finished_ = true;
  if (!options_.enabled) return;
  detail_ = summary;  // what was running is over
  if (total_ > 0 && done_ >= total_) fraction_ = 1;  // not 99% from rounding in the weights
  print(true);
}

std::string Progress::line(bool final_line) const {
  const double seconds = elapsed();
  std::string text = label_ + ": " + std::to_string(done_) + "/" + std::to_string(total_) + " " + unit_;
  if (total_ > 0) text += " (" + std::to_string(static_cast<int>(100 * fraction_)) + "%)";
  text += ", elapsed " + format_duration(seconds);
  if (!final_line) {
    const double remaining = fraction_ > 0 ? seconds * (1 - fraction_) / fraction_ : -1;
    text += ", remaining ~" + format_duration(remaining);
  }
  if (!detail_.empty()) text += (final_line ? "; " : "; now ") + detail_;
  return text;
}

void Progress::print(bool final_line) {
  last_print_ = std::chrono::steady_clock::now();
  std::string text = line(final_line);
  winsize size{};
  if (terminal_ && !final_line && ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 1 &&
      text.size() >= size.ws_col)
    text.resize(size.ws_col - 1u);  // a wrapped line could not be redrawn in place
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s%s", text.c_str(), final_line ? "\n" : "");
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
}

}  // namespace cipg
