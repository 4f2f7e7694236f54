#include "experiments/live_metrics.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>

#include <nlohmann/json.hpp>

namespace cipg {
namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::string utc_text(std::chrono::system_clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count();
  const std::time_t seconds = static_cast<std::time_t>(ms / 1000);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[40];
  const size_t n = std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &tm);
  std::snprintf(text + n, sizeof text - n, ".%03dZ", static_cast<int>(ms % 1000));
  return text;
}

}  // namespace

std::string live_metrics_line(const ExperimentSpec& spec, int run, const IterationMetrics& m, double elapsed_seconds,
                              std::chrono::system_clock::time_point time) {
  nlohmann::ordered_json j;
  j["experiment"] = spec.name();
  j["run"] = run;
  j["iteration"] = m.iteration;
  j["iterations"] = spec.iterations;
  j["time"] = utc_text(time);
  j["elapsed_seconds"] = elapsed_seconds;
  j["samples"] = m.samples;
  j["train_cpu_seconds"] = m.train_cpu_seconds;
  j["theta_norm"] = number_or_null(m.theta_norm);
  j["u_norm"] = number_or_null(m.u_norm);
  j["mean_steps"] = number_or_null(m.mean_steps);
  j["success_rate"] = number_or_null(m.success_rate);
  j["mean_return"] = number_or_null(m.mean_return);
  j["mse_vstar"] = number_or_null(m.mse_vstar);
  j["mse_vpi"] = number_or_null(m.mse_vpi);
  return j.dump();
}

LiveMetricsLog::LiveMetricsLog(std::filesystem::path dir)
    : path_(std::move(dir) / kLiveMetricsFile), start_(std::chrono::steady_clock::now()) {}

LiveMetricsLog::~LiveMetricsLog() {
  if (file_) std::fclose(file_);
}

void LiveMetricsLog::append(const ExperimentSpec& spec, int run, const IterationMetrics& m) {
  if (!warning_.empty()) return;
  try {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const std::string line = live_metrics_line(spec, run, m, elapsed, std::chrono::system_clock::now()) + "\n";
    if (!file_) {
      file_ = std::fopen(path_.c_str(), "a+");
      // a line torn by a killed process (kill -9) is ended, so the next one starts on its own line
      if (file_ && std::fseek(file_, -1, SEEK_END) == 0) {
        const int last = std::fgetc(file_);
        std::fseek(file_, 0, SEEK_END);  // from reading to writing needs a positioning call
        if (last != '\n' && last != EOF) std::fputc('\n', file_);
      }
    }
    if (!file_ || std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
      warning_ = "the live log " + path_.string() + " stopped: " + std::strerror(errno);
      if (file_) std::fclose(file_);
      file_ = nullptr;
      std::error_code ec;  // an empty log left by a failed first line says nothing: remove it
      if (std::filesystem::exists(path_, ec) && std::filesystem::file_size(path_, ec) == 0)
        std::filesystem::remove(path_, ec);
    }
  } catch (const std::exception& e) {  // a log line must never stop a run
    warning_ = "the live log " + path_.string() + " stopped: " + e.what();
  }
}

}  // namespace cipg
