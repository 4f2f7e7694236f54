#include "experiments/tables.h"

#include <cmath>
#include <sstream>

#include "core/io.h"
#include "core/params.h"
#include "experiments/stats.h"

namespace cipg {
namespace fs = std::filesystem;

std::string csv_number(double x) { return std::isfinite(x) ? format_double(x) : ""; }

void write_result_tables(const fs::path& dir, const ExperimentSpec& spec, const std::vector<RunResult>& runs) {
  ensure_writable_directory(dir, "output folder");
  const size_t n_states = runs.empty() || runs[0].iterations.empty() ? 0 : runs[0].iterations[0].left_probability.size();
  {
    std::ostringstream raw;
    raw << "run,seed,iteration,samples,status,mean_steps,success_rate,mse_vstar,mse_vpi,theta_norm,u_norm";
    for (size_t s = 1; s <= n_states; ++s) raw << ",p_left_" << s;
    raw << '\n';
    for (const auto& r : runs)
      for (const auto& m : r.iterations) {
        raw << r.run << ',' << r.seed << ',' << m.iteration << ',' << m.samples << ',' << (r.diverged ? "diverged" : "ok")
            << ',' << csv_number(m.mean_steps) << ',' << csv_number(m.success_rate) << ',' << csv_number(m.mse_vstar)
            << ',' << csv_number(m.mse_vpi) << ',' << csv_number(m.theta_norm) << ',' << csv_number(m.u_norm);
        for (double p : m.left_probability) raw << ',' << csv_number(p);
        raw << '\n';
      }
    write_file_atomic(dir / "raw.csv", raw.str());
  }
  {
    std::ostringstream t;
    t << "run,seed,status,iterations_completed,fault_iteration,fault_source,fault,train_cpu_s,eval_cpu_s\n";
    for (const auto& r : runs)
      t << r.run << ',' << r.seed << ',' << (r.diverged ? "diverged" : "ok") << ','
        << (r.iterations.empty() ? 0 : r.iterations.back().iteration) << ','
        << (r.diverged ? std::to_string(r.fault.iteration) : "") << ',' << (r.diverged ? r.fault.source : "") << ",\""
        << r.fault_text << "\"," << format_double(r.train_cpu_seconds) << ',' << format_double(r.eval_cpu_seconds)
        << '\n';
    write_file_atomic(dir / "runs.csv", t.str());
  }
  {
    int used = 0, excluded = 0;
    for (const auto& r : runs) (r.diverged ? excluded : used)++;
    const char* metrics[] = {"mean_steps", "success_rate", "mse_vstar", "mse_vpi", "theta_norm", "u_norm"};
    std::ostringstream s;
    s << "iteration,samples,runs_used,runs_excluded";
    for (const char* m : metrics) s << ',' << m << "_mean," << m << "_lo," << m << "_hi";
    for (size_t st = 1; st <= n_states; ++st) s << ",p_left_" << st << "_mean";
    s << '\n';
    for (int it = 0; it <= spec.iterations; ++it) {
      std::vector<std::vector<double>> values(6);
      std::vector<std::vector<double>> left(n_states);
      // a row for every iteration, even when every run diverged (the counts say so)
      const long long samples = static_cast<long long>(it) * spec.algorithm_params.samples_per_iteration;
      for (const auto& r : runs) {
        if (r.diverged || it >= static_cast<int>(r.iterations.size())) continue;
        const IterationMetrics& m = r.iterations[static_cast<size_t>(it)];
        const double v[] = {m.mean_steps, m.success_rate, m.mse_vstar, m.mse_vpi, m.theta_norm, m.u_norm};
        for (int k = 0; k < 6; ++k) values[static_cast<size_t>(k)].push_back(v[k]);
        for (size_t st = 0; st < n_states && st < m.left_probability.size(); ++st) left[st].push_back(m.left_probability[st]);
      }
      s << it << ',' << samples << ',' << used << ',' << excluded;
      for (const auto& v : values) {
        const MeanInterval mi = mean_interval(v);
        s << ',' << csv_number(mi.mean) << ',' << csv_number(mi.low) << ',' << csv_number(mi.high);
      }
      for (const auto& v : left) s << ',' << csv_number(mean_interval(v).mean);
      s << '\n';
    }
    write_file_atomic(dir / "summary.csv", s.str());
  }
}

}  // namespace cipg
