#pragma once
// The live metrics log of an experiment folder: metrics.jsonl gets one JSON object per line for
// every evaluated iteration of every run, appended and flushed the moment the iteration is done,
// so `tail -f` follows a run while it runs. The lines carry wall-clock times, so they are a log,
// not a result: the run records, tables and figures never read them, and their order depends on
// the thread schedule (docs/results.md lists the keys).

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "experiments/experiment.h"

namespace cipg {

/// File name of the live log inside an experiment folder.
inline constexpr const char* kLiveMetricsFile = "metrics.jsonl";

/// One JSON line (without the newline) for iteration `m` of run `run` of `spec`, `elapsed_seconds`
/// after the log was opened, at wall-clock `time` (UTC, ISO 8601); NaN metrics are null.
std::string live_metrics_line(const ExperimentSpec& spec, int run, const IterationMetrics& m, double elapsed_seconds,
                              std::chrono::system_clock::time_point time);

/// Appends lines to one experiment's metrics.jsonl. Not thread-safe: callers serialise.
class LiveMetricsLog {
 public:
  /// The log of folder `dir` (opened for appending at the first line).
  explicit LiveMetricsLog(std::filesystem::path dir);
  ~LiveMetricsLog();
  LiveMetricsLog(const LiveMetricsLog&) = delete;
  LiveMetricsLog& operator=(const LiveMetricsLog&) = delete;

  /// Appends and flushes the line of iteration `m` of run `run`; if the file cannot be written
  /// (a full disk), stops logging and keeps the reason for warning(). Never throws.
  void append(const ExperimentSpec& spec, int run, const IterationMetrics& m);
  /// Empty, or why the log stopped ("metrics.jsonl in ...: no space left on device").
  const std::string& warning() const { return warning_; }

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  std::string warning_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace cipg
