#include <iostream>

#include "cli/commands.h"
#include "core/error.h"
#include "core/io.h"
#include "core/progress.h"
#include "paper/fig2.h"

namespace cipg::cli {

int run_figure(const FigureOptions& o) {
  require_input(o.name == "fig2", "figure: unknown figure '" + o.name +
                                      "'; valid figures: fig2 (the others come from `cipg reproduce`)");
  const ParamMap env_params = parse_assignments(o.env_params, "--env-param");
  const Fig2Params params = make_params<Fig2Params>(parse_assignments(o.params, "--set"), "figure fig2");
  const std::string out = o.out.empty() ? default_output_folder("fig2") : o.out;
  Progress progress("figure fig2", params.runs, "runs", progress_options(o.progress));
  const Fig2Result result = run_fig2(params, env_params, o.threads, [&](int n) { progress.update(n, ""); });
  progress.finish();
  for (const auto& w : write_fig2(out, params, env_params, result)) std::cerr << "cipg: warning: " << w << '\n';
  StandardOutput stdout_file;
  std::ostream& text = stdout_file.stream();
  text << "Fig. 2: ||theta|| at 500 / 2000 / " << params.samples << " samples (mean over " << params.runs
            << " runs)\n";
  auto at = [&](const NormCurve& c, int k) {
    for (size_t i = 0; i < result.sample_counts.size(); ++i)
      if (result.sample_counts[i] >= k) return c.theta_norm[i].mean;
    return c.theta_norm.back().mean;
  };
  for (const auto& c : result.curves)
    text << "  " << c.critic << " (xi " << c.xi << "): " << at(c, 500) << " / " << at(c, 2000) << " / "
              << at(c, params.samples) << (c.diverged_runs ? "  [" + std::to_string(c.diverged_runs) + " runs diverged]" : "")
              << '\n';
  text << "crossings of the mean curves:\n";
  for (const auto& c : result.crossings)
    text << "  " << c.a << " x " << c.b << ": "
              << (c.sample < 0 ? std::string("none") : "at " + std::to_string(static_cast<int>(c.sample + 0.5)) + " samples")
              << '\n';
  text << "written to " << out << '\n';
  stdout_file.commit();
  return 0;
}

}  // namespace cipg::cli
