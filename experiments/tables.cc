#include "experiments/tables.h"

#include <cmath>
#include <iterator>
#include <sstream>

#include "core/io.h"
#include "core/params.h"
#include "experiments/stats.h"

namespace cipg {
namespace fs = std::filesystem;

std::string csv_number(double x) { return std::isfinite(x) ? format_double(x) : ""; }

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

ResultTables::ResultTables(const fs::path& dir, const ExperimentSpec& spec)
    : dir_(dir), spec_(spec), per_iteration_(static_cast<size_t>(std::max(spec.iterations, 0)) + 1) {
  ensure_writable_directory(dir, "output folder");
  raw_ = std::make_unique<AtomicFile>(dir / "raw.csv");
  runs_ = std::make_unique<AtomicFile>(dir / "runs.csv");
  runs_->stream() << "run,seed,status,iterations_completed,fault_iteration,fault_source,fault,train_cpu_s,eval_cpu_s\n";
}

ResultTables::~ResultTables() = default;

// raw.csv's header has one p_left column per chain state, as many as the first run has
void ResultTables::start(size_t n_states) {
  started_ = true;
  n_states_ = n_states;
  std::ostream& raw = raw_->stream();
  raw << "run,seed,iteration,samples,status,mean_steps,success_rate,mse_vstar,mse_vpi,theta_norm,u_norm,mean_return";
  for (size_t s = 1; s <= n_states_; ++s) raw << ",p_left_" << s;
  raw << '\n';
}

void ResultTables::add(const RunResult& r) {
  if (!started_) start(r.iterations.empty() ? 0 : r.iterations[0].left_probability.size());
  std::ostream& raw = raw_->stream();
  for (const auto& m : r.iterations) {
    raw << r.run << ',' << r.seed << ',' << m.iteration << ',' << m.samples << ',' << (r.diverged ? "diverged" : "ok")
        << ',' << csv_number(m.mean_steps) << ',' << csv_number(m.success_rate) << ',' << csv_number(m.mse_vstar)
        << ',' << csv_number(m.mse_vpi) << ',' << csv_number(m.theta_norm) << ',' << csv_number(m.u_norm) << ','
        << csv_number(m.mean_return);
    for (double p : m.left_probability) raw << ',' << csv_number(p);
    raw << '\n';
  }
  runs_->stream() << r.run << ',' << r.seed << ',' << (r.diverged ? "diverged" : "ok") << ','
                  << (r.iterations.empty() ? 0 : r.iterations.back().iteration) << ','
                  << (r.diverged ? std::to_string(r.fault.iteration) : "") << ',' << (r.diverged ? r.fault.source : "")
                  << ",\"" << r.fault_text << "\"," << format_double(r.train_cpu_seconds) << ','
                  << format_double(r.eval_cpu_seconds) << '\n';
  (r.diverged ? excluded_ : used_)++;
  if (r.diverged) return;
  for (size_t it = 0; it < per_iteration_.size() && it < r.iterations.size(); ++it)
    per_iteration_[it].push_back(r.iterations[it]);
}

void ResultTables::commit() {
  if (!started_) start(0);
  const char* metrics[] = {"mean_steps", "success_rate", "mse_vstar", "mse_vpi", "theta_norm", "u_norm", "mean_return"};
  std::ostringstream s;  // one row per iteration: small, whatever the number of runs
  s << "iteration,samples,runs_used,runs_excluded";
  for (const char* m : metrics) s << ',' << m << "_mean," << m << "_lo," << m << "_hi";
  for (size_t st = 1; st <= n_states_; ++st) s << ",p_left_" << st << "_mean";
  s << '\n';
  for (int it = 0; it <= spec_.iterations; ++it) {
    std::vector<std::vector<double>> values(std::size(metrics));
    std::vector<std::vector<double>> left(n_states_);
    // a row for every iteration, even when every run diverged (the counts say so)
    const long long samples = static_cast<long long>(it) * spec_.protocol.samples_per_iteration;
    for (const IterationMetrics& m : per_iteration_[static_cast<size_t>(it)]) {
      const double v[] = {m.mean_steps, m.success_rate, m.mse_vstar, m.mse_vpi, m.theta_norm, m.u_norm, m.mean_return};
      for (size_t k = 0; k < std::size(v); ++k) values[k].push_back(v[k]);
      for (size_t st = 0; st < n_states_ && st < m.left_probability.size(); ++st) left[st].push_back(m.left_probability[st]);
    }
    s << it << ',' << samples << ',' << used_ << ',' << excluded_;
    for (const auto& v : values) {
      const MeanInterval mi = mean_interval(v);
      s << ',' << csv_number(mi.mean) << ',' << csv_number(mi.low) << ',' << csv_number(mi.high);
    }
    for (const auto& v : left) s << ',' << csv_number(mean_interval(v).mean);
    s << '\n';
  }
  raw_->commit();
  runs_->commit();
  write_file_atomic(dir_ / "summary.csv", s.str());
}

void write_result_tables(const fs::path& dir, const ExperimentSpec& spec, const std::vector<RunResult>& runs) {
  ResultTables tables(dir, spec);
  for (const auto& r : runs) tables.add(r);
  tables.commit();
}

}  // namespace cipg
