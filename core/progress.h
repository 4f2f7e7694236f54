#pragma once
// Progress of a long phase on standard error. On a terminal one line is redrawn in place (at most
// ten times a second); off a terminal (a pipe, a log file, a batch job) a plain line is printed
// when the phase starts, then at most every `interval_seconds`, and when it ends, so logs show
// that work is happening. Results never go through here: they belong on standard output.

#include <chrono>
#include <mutex>
#include <string>

namespace cipg {

/// How progress is shown.
struct ProgressOptions {
  bool enabled = true;         ///< false: nothing is printed (--quiet)
  double interval_seconds = 5; ///< off a terminal: seconds between lines (CIPG_PROGRESS_SECONDS overrides)
  int terminal = -1;           ///< 1: draw as on a terminal, 0: plain lines, -1: ask isatty(stderr)
};

/// The default options: enabled as given, the interval from CIPG_PROGRESS_SECONDS (seconds, a
/// number in (0, 1e6)) if it is set, else 5 s. Throws InputError naming the variable if it is set
/// to anything else (the executable checks it before any work).
ProgressOptions progress_options(bool enabled);

/// "m:ss" or "h:mm:ss"; "--:--" for a negative or absurd duration (seconds).
std::string format_duration(double seconds);

/// One phase's progress: `done` out of `total` units (runs, frames, videos), with a remaining-time
/// estimate from the fraction of `total_weight` finished. Thread-safe.
class Progress {
 public:
  /// Starts the phase `label` ("run", "reproduce: videos") of `total` `unit`s ("runs", "frames").
  Progress(std::string label, long long total, std::string unit, const ProgressOptions& options);
  /// Ends the line (as finish("") would) if finish was not called.
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// Records `done` units finished and `fraction` (0-1) of the work done (for the estimate; < 0:
  /// done / total), with `detail` saying what is running now; prints if it is time to.
  void update(long long done, const std::string& detail, double fraction = -1);
  /// Replaces the total (an upper bound known better at the end, e.g. frames of episodes that ended early).
  void set_total(long long total);
  /// Prints the final line of the phase (with `summary` if not empty) and stops printing.
  void finish(const std::string& summary = "");
  /// Seconds since the phase started.
  double elapsed() const;

 private:
  std::string line(bool final_line) const;  // under mutex_
  void print(bool final_line);              // under mutex_

  std::string label_, unit_;
  long long total_;
  ProgressOptions options_;
  bool terminal_;
  bool finished_ = false;
  long long done_ = 0;
  double fraction_ = 0;
  std::string detail_;
  std::chrono::steady_clock::time_point start_, last_print_;
  mutable std::mutex mutex_;
};

}  // namespace cipg
