#include "paper/profiles.h"

#include <algorithm>
#include <cmath>

#include "experiments/plot.h"
#include "experiments/stats.h"
#include "paper/readings.h"
#include "paper/report_data.h"

namespace cipg::report {
namespace {
namespace fs = std::filesystem;

// One profile: a task, the iteration its claims are read at, and which side of tau is better.
struct ProfileSpec {
  const char* task;
  const char* title;
  int iteration;
  ProfileSide side;
  double paper;  ///< the paper's number at that iteration (the tau REPORT.md tabulates)
  const char* claim;
};

// Figs. 6-7: CIPG-RRC about 2800 balancing steps after 30 iterations (more is better);
// Figs. 9-10: under 800 steps to the goal after 3 iterations (fewer is better)
const ProfileSpec kProfiles[] = {
    {"pendulum", "inverted pendulum", 30, ProfileSide::kAbove, 2800, "Figs. 6-7: about 2800 steps after 30"},
    {"mountain_car", "mountain car", 3, ProfileSide::kBelow, 800, "Figs. 9-10: under 800 steps after 3"},
};

std::string stem_of(const ProfileSpec& p, const Reading& r) {
  const std::string v = reading_variant(r);
  return std::string("profile-") + p.task + (v.empty() ? "" : "-" + r.id);
}

int profile_iteration(const ReportContext& ctx, const ProfileSpec& p) {
  return std::min(p.iteration, task_iterations(ctx, p.task));
}

}  // namespace

std::vector<std::string> write_performance_profiles(const ReportContext& ctx) {
  std::vector<std::string> warnings;
  for (const ProfileSpec& p : kProfiles) {
    const int it = profile_iteration(ctx, p);
    for (const Reading& r : paper_readings()) {
      const std::string v = reading_variant(r);
      const ReportJob* any = find_job(ctx, v, p.task, "analytic", "c-pg");
      if (!any) continue;
      const double cap = episode_step_cap(any);  // the profile's x range is [0, cap]
      std::vector<double> taus;
      for (int k = 0; k <= 100; ++k) taus.push_back(cap * k / 100.0);
      Figure f;
      f.title = std::string("performance profile, ") + p.title + ", after iteration " + std::to_string(it) + " (" +
                r.id + ")";
      f.xlabel = p.side == ProfileSide::kAbove ? "tau (mean balancing steps)" : "tau (mean steps to the goal)";
      f.ylabel =
          p.side == ProfileSide::kAbove ? "fraction of runs with steps > tau" : "fraction of runs with steps < tau";
      f.y_range = std::make_pair(-0.02, 1.02);
      f.feasible = std::make_pair(0.0, 1.0);
      f.paper_style = true;
      int most = 0;
      for (const char* a : kAlgorithms) {
        const std::vector<double> scores =
            metric_runs(find_job(ctx, v, p.task, "analytic", a), it, &IterationMetrics::mean_steps);
        most = std::max(most, static_cast<int>(std::count_if(scores.begin(), scores.end(),
                                                             [](double x) { return std::isfinite(x); })));
        const std::vector<MeanInterval> prof = performance_profile(scores, taus, p.side);
        Series s;
        s.title = a;
        for (size_t i = 0; i < taus.size() && std::isfinite(prof.empty() ? 0.0 : prof[0].mean); ++i) {
          s.x.push_back(taus[i]);
          s.y.push_back(prof[i].mean);
          s.lo.push_back(prof[i].low);
          s.hi.push_back(prof[i].high);
        }
        f.series.push_back(std::move(s));
      }
      f.caption = band_caption(most, "fraction of runs");
      std::string error;
      if (!write_figure(f, ctx.out / "figures" / stem_of(p, r), &error)) warnings.push_back(error);
    }
  }
  return warnings;
}

void write_profile_section(std::ostream& md, const ReportContext& ctx) {
  md << "## Performance profiles\n\nFor each threshold tau, the fraction of runs whose mean episode length is beyond "
        "tau (more balancing steps on the pendulum, fewer steps to the goal on the car), at the paper's iteration of "
        "each claim, with 95% bootstrap bands (docs/statistics.md). The table reads the profiles at the paper's "
        "number.\n\n| profile | reading";
  for (const char* a : kAlgorithms) md << " | " << a;
  md << " |\n|---|---";
  for (size_t i = 0; i < std::size(kAlgorithms); ++i) md << "|---";
  md << "|\n";
  for (const ProfileSpec& p : kProfiles) {
    const int it = profile_iteration(ctx, p);
    for (const Reading& r : paper_readings()) {
      const std::string v = reading_variant(r);
      if (!find_job(ctx, v, p.task, "analytic", "c-pg")) continue;
      md << "| " << p.task << ": runs with steps " << (p.side == ProfileSide::kAbove ? "> " : "< ") << fmt(p.paper, 4)
         << " after iteration " << it << " (" << p.claim << ") | " << r.id;
      for (const char* a : kAlgorithms) {
        const std::vector<double> scores =
            metric_runs(find_job(ctx, v, p.task, "analytic", a), it, &IterationMetrics::mean_steps);
        md << " | "
           << fmt_mi(performance_profile(scores, {p.paper}, p.side)[0], 2);
      }
      md << " |\n";
    }
  }
  md << "\n";
  for (const ProfileSpec& p : kProfiles)
    for (const Reading& r : paper_readings())
      if (find_job(ctx, reading_variant(r), p.task, "analytic", "c-pg"))
        md << "![" << stem_of(p, r) << "](figures/" << stem_of(p, r) << ".png)\n\n";
}

}  // namespace cipg::report
