// The paper's figures 3-4, 6-7 and 9-10, drawn from the main experiments.
#include <algorithm>
#include <limits>

#include "experiments/plot.h"
#include "experiments/stats.h"
#include "paper/readings.h"
#include "paper/report.h"
#include "paper/report_data.h"

namespace cipg {
namespace fs = std::filesystem;
using report::find_job;
using report::kAlgorithms;
using report::metric_at;

namespace {

// The fewest and most runs behind any point of a figure, for its caption.
struct RunCount {
  int fewest = std::numeric_limits<int>::max(), most = 0;
  void add(int n) {
    fewest = std::min(fewest, n);
    most = std::max(most, n);
  }
};

// what the shaded band of a figure of means is, and over how many runs
std::string caption_of(const RunCount& runs) {
  if (runs.most == 0) return "";
  std::string c = band_caption(runs.most);
  if (runs.fewest < runs.most) c += "; " + std::to_string(runs.fewest) + " where runs diverged";
  return c;
}

// the mean curve of a metric over iterations, with its interval band
Series series_of(const ReportJob* job, double IterationMetrics::*field, const std::string& title, RunCount& runs) {
  Series s;
  s.title = title;
  if (!job) return s;
  for (int it = 0; it <= job->spec.iterations; ++it) {
    const MeanInterval m = metric_at(job, it, field);
    if (m.n == 0) continue;
    runs.add(m.n);
    s.x.push_back(it);
    s.y.push_back(m.mean);
    s.lo.push_back(m.low);
    s.hi.push_back(m.high);
  }
  return s;
}

void add_warning(std::vector<std::string>& w, bool ok, const std::string& error) {
  if (!ok) w.push_back(error);
}

// Fig. 3: chain MSE against V* (and against V^pi)
void write_fig3(const ReportContext& ctx, const fs::path& dir, std::vector<std::string>& warnings) {
  std::string error;
  Figure f;
  f.title = "Fig. 3: chain walk, MSE of the critic against V*";
  f.xlabel = "iteration (1000 samples each)";
  f.ylabel = "mean over states of (V - V*)^2";
  f.log_y = true;
  f.feasible = std::make_pair(0.0, std::numeric_limits<double>::infinity());
  f.paper_style = true;
  RunCount runs;
  for (const char* a : kAlgorithms)
    f.series.push_back(series_of(find_job(ctx, "", "chain", "analytic", a), &IterationMetrics::mse_vstar, a, runs));
  f.caption = caption_of(runs);
  add_warning(warnings, write_figure(f, dir / "fig3", &error), error);
  f.title = "Chain walk, MSE of the critic against the value of its current policy";
  f.ylabel = "mean over states of (V - V^pi)^2";
  f.series.clear();
  runs = RunCount();
  for (const char* a : kAlgorithms)
    f.series.push_back(series_of(find_job(ctx, "", "chain", "analytic", a), &IterationMetrics::mse_vpi, a, runs));
  f.caption = caption_of(runs);
  add_warning(warnings, write_figure(f, dir / "fig3-vpi", &error), error);
}

// Fig. 4: P(left | s) after selected iterations, one figure per algorithm
void write_fig4(const ReportContext& ctx, const fs::path& dir, std::vector<std::string>& warnings) {
  std::string error;
  for (const char* a : kAlgorithms) {
    const ReportJob* job = find_job(ctx, "", "chain", "analytic", a);
    if (!job) continue;
    Figure f;
    f.title = std::string("Fig. 4: chain walk, P(left | s) of ") + a;
    f.xlabel = "state";
    f.ylabel = "P(left | s)";
    f.y_range = std::make_pair(-0.02, 1.02);
    f.feasible = std::make_pair(0.0, 1.0);
    f.paper_style = true;
    RunCount runs;
    const int last = job->spec.iterations;
    std::vector<int> its;
    for (int it : {1, 2, 6, last})
      if (it >= 1 && it <= last && std::find(its.begin(), its.end(), it) == its.end()) its.push_back(it);
    for (int it : its) {
      Series s;
      s.title = "after iteration " + std::to_string(it);
      std::vector<std::vector<double>> per_state;
      for (const auto& r : job->runs) {
        if (r.diverged || it >= static_cast<int>(r.iterations.size())) continue;
        const auto& left = r.iterations[it].left_probability;
        per_state.resize(left.size());
        for (size_t st = 0; st < left.size(); ++st) per_state[st].push_back(left[st]);
      }
      for (size_t st = 0; st < per_state.size(); ++st) {
        const MeanInterval m = mean_interval(per_state[st]);
        runs.add(m.n);
        s.x.push_back(static_cast<double>(st + 1));
        s.y.push_back(m.mean);
        s.lo.push_back(m.low);
        s.hi.push_back(m.high);
      }
      f.series.push_back(std::move(s));
    }
    Series opt;
    opt.title = "optimal policy";
    const size_t n = f.series.empty() ? 20 : f.series[0].x.size();
    for (size_t st = 0; st < n; ++st) {
      opt.x.push_back(static_cast<double>(st + 1));
      opt.y.push_back(2 * st < n ? 1.0 : 0.0);
    }
    f.series.push_back(opt);
    f.caption = caption_of(runs);
    add_warning(warnings, write_figure(f, dir / (std::string("fig4-") + a), &error), error);
  }
}

// Figs. 6-7, 9-10, for each reading and backend present (stems fig6[-bullet][-<reading>])
void write_episodic_figures(const ReportContext& ctx, const fs::path& dir, std::vector<std::string>& warnings) {
  std::string error;
  struct Panel {
    const char* env;
    const char* stem;
    const char* title;
    double IterationMetrics::*field;
    const char* ylabel;
  };
  const Panel panels[] = {
      {"pendulum", "fig6", "Fig. 6: inverted pendulum, mean balancing steps", &IterationMetrics::mean_steps, "steps"},
      {"pendulum", "fig7", "Fig. 7: inverted pendulum, success rate", &IterationMetrics::success_rate, "success rate"},
      {"mountain_car", "fig9", "Fig. 9: mountain car, mean steps to the goal", &IterationMetrics::mean_steps, "steps"},
      {"mountain_car", "fig10", "Fig. 10: mountain car, success rate", &IterationMetrics::success_rate,
       "success rate"}};
  for (const Panel& p : panels) {
    for (const Reading& reading : paper_readings()) {
      for (const char* backend : {"analytic", "bullet", "box2d"}) {
        const std::string variant = reading_variant(reading);
        const ReportJob* any = find_job(ctx, variant, p.env, backend, "c-pg");
        if (!any) continue;
        Figure f;
        if (p.field == &IterationMetrics::success_rate) {
          f.y_range = std::make_pair(-0.02, 1.02);
          f.feasible = std::make_pair(0.0, 1.0);
        } else {
          f.feasible = std::make_pair(0.0, report::episode_step_cap(any));
        }
        f.title = std::string(p.title) + " (" + backend + (variant.empty() ? "" : ", " + reading.id) + ")";
        f.xlabel = "iteration";
        f.ylabel = p.ylabel;
        f.paper_style = true;
        RunCount runs;
        for (const char* a : kAlgorithms)
          f.series.push_back(series_of(find_job(ctx, variant, p.env, backend, a), p.field, a, runs));
        f.caption = caption_of(runs);
        const std::string stem = std::string(p.stem) +
                                 (std::string(backend) == "analytic" ? "" : std::string("-") + backend) +
                                 (variant.empty() ? "" : "-" + reading.id);
        add_warning(warnings, write_figure(f, dir / stem, &error), error);
      }
    }
  }
}

}  // namespace

std::vector<std::string> write_paper_figures(const ReportContext& ctx) {
  std::vector<std::string> warnings;
  const fs::path dir = ctx.out / "figures";
  write_fig3(ctx, dir, warnings);
  write_fig4(ctx, dir, warnings);
  write_episodic_figures(ctx, dir, warnings);
  return warnings;
}

}  // namespace cipg
