#include "paper/reproduce.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/interrupt.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "core/progress.h"
#include "envs/registry.h"
#include "experiments/budget.h"
#include "experiments/config_file.h"
#include "experiments/jobs.h"
#include "experiments/plot.h"
#include "experiments/stats.h"
#include "paper/fig2.h"
#include "paper/gallery.h"
#include "paper/profiles.h"
#include "paper/readings.h"
#include "paper/report.h"
#include "paper/sensitivity.h"

namespace cipg {
namespace fs = std::filesystem;

int ReproduceProfile::task_iterations(const Task& task) const {
  if (iterations > 0) return iterations;
  return std::max(1, static_cast<int>(std::lround(task.protocol.iterations * iteration_fraction)));
}

int ReproduceProfile::task_samples(const Task& task) const {
  return samples > 0 ? samples : task.protocol.samples_per_iteration;
}

ReproduceProfile reproduce_profile(const std::string& name) {
  ReproduceProfile p;
  p.name = name;
  if (name == "paper") return p;
  if (name == "quick") {
    p.runs = 5;
    p.eval_episodes = 20;
    p.iteration_fraction = 0.5;
    p.fig2_runs = 10;
    p.ablation_runs = 3;
    p.ablation_episodes = 10;
    p.sensitivity_runs = 3;
    p.sensitivity_episodes = 10;
    p.count_resamples = 50;
    return p;
  }
  if (name == "tiny") {
    p.runs = 2;
    p.eval_episodes = 2;
    p.iterations = 2;
    p.samples = 200;
    p.fig2_runs = 2;
    p.fig2_samples = 500;
    p.ablation_runs = 1;
    p.ablation_episodes = 2;
    p.sensitivity_runs = 2;
    p.sensitivity_episodes = 2;
    p.count_resamples = 10;
    return p;
  }
  throw InputError("unknown profile '" + name + "'; valid profiles: " + join_names(reproduce_profile_names()));
}

std::vector<std::string> reproduce_profile_names() { return {"paper", "quick", "tiny"}; }

namespace {

ParamMap profile_overrides(const ReproduceProfile& p, const Task& task, unsigned long long seed, bool ablation) {
  ParamMap o;
  o["runs"] = std::to_string(ablation ? p.ablation_runs : p.runs);
  o["eval_episodes"] = std::to_string(ablation ? p.ablation_episodes : p.eval_episodes);
  o["seed"] = std::to_string(seed);
  o["iterations"] = std::to_string(p.task_iterations(task));
  o["samples_per_iteration"] = std::to_string(p.task_samples(task));
  return o;
}

std::string reproduce_config_text(const ReproduceOptions& o, const ReproduceProfile& p) {
  std::ostringstream s;
  // TOML integers are int64: a seed from 2^63 up is written as a string of its digits
  const std::string seed_text =
      o.seed > 9223372036854775807ULL ? "\"" + std::to_string(o.seed) + "\"" : std::to_string(o.seed);
  s << "# cipg reproduce invocation\nprofile = \"" << p.name << "\"\nbackend = \"" << o.backend
    << "\"\nseed = " << seed_text << "\nruns = " << p.runs << "\neval_episodes = " << p.eval_episodes << '\n';
  for (const auto& id : paper_task_ids()) {
    const Task& task = find_task(id);
    s << id << "_iterations = " << p.task_iterations(task) << '\n'
      << id << "_samples = " << p.task_samples(task) << '\n';
  }
  s << "fig2_runs = " << p.fig2_runs << "\nfig2_samples = " << p.fig2_samples
    << "\nablations = " << (p.ablations ? "true" : "false") << "\nablation_runs = " << p.ablation_runs
    << "\nablation_episodes = " << p.ablation_episodes << "\nsensitivity = " << (p.sensitivity ? "true" : "false")
    << "\nsensitivity_runs = " << p.sensitivity_runs << "\nsensitivity_episodes = " << p.sensitivity_episodes << '\n';
  return s.str();
}

}  // namespace

int reproduce(const ReproduceOptions& o) {
  const ReproduceProfile profile = reproduce_profile(o.profile);
  require_input(o.backend == "analytic" || o.backend == "physics",
                "reproduce: unknown backend '" + o.backend + "'; valid backends: analytic, physics");
  const auto wall_start = std::chrono::steady_clock::now();
  const fs::path out = o.out;
  const std::string invocation = reproduce_config_text(o, profile);
  const fs::path invocation_path = out / "reproduce.toml";

  // --- the experiments (built, not run: nothing is written before everything is validated) ---
  std::vector<ExperimentJob> jobs;
  std::vector<ReportJob> report_jobs;
  // `folder` holds the experiment's folder (out, out/readings/<id> or out/ablations/<id>)
  auto add = [&](const std::string& variant, const fs::path& folder, const std::string& env, const std::string& backend,
                 const std::string& algorithm, const ParamMap& env_params, ParamMap overrides, bool ablation) {
    for (const auto& [k, v] : profile_overrides(profile, find_task(env), o.seed, ablation))
      if (!overrides.count(k)) overrides[k] = v;
    ExperimentSpec spec = make_experiment(env, backend, algorithm, env_params, overrides);
    const fs::path dir = folder / spec.name();
    jobs.push_back({spec, dir});
    report_jobs.push_back({variant, spec, dir, {}});
  };
  for (const auto& env : paper_task_ids()) {
    const Task& task = find_task(env);
    std::vector<std::string> backends = {"analytic"};
    if (o.backend == "physics" && !task.physics_backend.empty()) {
      find_environment(env, task.physics_backend);  // a clear error if the physics backend is not built
      backends.push_back(task.physics_backend);
    }
    for (const Reading& reading : paper_readings()) {
      const std::string variant = reading_variant(reading);
      for (const auto& backend : backends) {
        if (backend != "analytic" && !reading.physics) continue;
        for (const auto& algorithm : paper_algorithms())
          add(variant, variant.empty() ? out : out / variant, env, backend, algorithm, {}, reading.params, false);
      }
    }
  }
  if (profile.ablations) {
    for (const auto& v : ablation_variants()) {
      for (const auto& alg : v.algorithms)
        add(v.id, out / "ablations" / v.id, v.env, "analytic", alg, v.env_params, v.params, true);
    }
  }
  std::map<std::string, std::string> fallback;  // sensitivity rows read the algorithms they do not rerun
  if (profile.sensitivity) {
    for (const SensitivityVariant& v : sensitivity_variants()) {
      ParamMap params;
      for (const Reading& r : paper_readings())
        if (r.id == v.reading) params = r.params;
      for (const auto& [k, value] : v.params) params[k] = value;
      const SensitivityScale scale = sensitivity_scale(v, profile);
      params["runs"] = std::to_string(scale.runs);
      params["eval_episodes"] = std::to_string(scale.episodes);
      params["iterations"] = std::to_string(scale.iterations);
      const std::string variant = sensitivity_variant(v);
      for (const auto& alg : v.algorithms) add(variant, out / variant, v.task, "analytic", alg, {}, params, false);
      fallback[variant] = sensitivity_baseline(v);
    }
  }
  Fig2Params fig2;
  fig2.runs = profile.fig2_runs;
  fig2.samples = profile.fig2_samples;
  fig2.seed = o.seed;

  // --- validate everything before the first write (and again under the folder's lock) ----------
  // The folder must be a reproduction's (reproduce.toml; core/output_folder.h) or empty; resuming
  // needs the same reproduce.toml and, in every experiment folder already there, the same config.
  auto validate = [&] {
    require_folder_kind(out, FolderKind::kReproduction, "reproduce");
    if (folder_kind(out) == FolderKind::kEmpty) return;
    if (!o.resume)
      throw InputError("output folder '" + out.string() +
                       "' already holds results; pass --resume to finish them, or choose another --out");
    if (read_file(invocation_path, "reproduce.toml") != invocation)
      throw InputError("cannot resume into '" + out.string() +
                       "': it was started with a different profile, backend or seed (see its reproduce.toml)");
    std::error_code ec;
    for (const auto& job : jobs) {
      require_folder_kind(job.dir, FolderKind::kRun, "reproduce");
      const fs::path config = job.dir / "config.toml";
      if (fs::exists(config, ec) && read_file(config, "config") != experiment_config_toml(job.spec))
        throw InputError(
            "cannot resume into '" + out.string() + "': the configuration of " +
            job.dir.lexically_relative(out).string() +
            " differs from this invocation's (its config.toml); nothing was written; choose another --out");
    }
    require_folder_kind(out / "fig2", FolderKind::kFig2, "reproduce");
  };
  validate();
  {
    std::vector<const ExperimentSpec*> specs;
    for (const auto& j : jobs) specs.push_back(&j.spec);
    check_budget(estimate_work(specs), {resolve_threads(o.threads)}, o.force, "reproduce");
  }
  ensure_writable_directory(out, "output folder");
  const FolderLock lock(out);  // refuses a second run or reproduce on this folder
  validate();                  // another process may have written between the check and the lock
  write_file_atomic(invocation_path, invocation);
  write_status(out, "running\n");
  // An error that stops the work (a full disk: OutputError) leaves STATUS "incomplete" with the
  // error, never "running"; the executable then reports it with exit 1.
  try {
    // An interrupt in any phase: STATUS "incomplete" (with what is missing) and exit code 130.
    auto stop_interrupted = [&](const std::string& phase, const std::string& details, size_t computed) {
      write_status(out, "incomplete: interrupted " + phase + "\n" + details +
                                            "run the same command with --resume to compute only what is missing\n");
      std::cerr << "cipg: interrupted (" << interrupt_cause() << ") " << phase << "; " << computed << " runs finished and kept in " << out.string()
                << " (see STATUS); rerun with --resume\n";
      return 130;
    };

    // --- Fig. 2 (fast; recomputed on resume, deterministic) -------------------------------------
    std::optional<Fig2Result> fig2_computed;
    try {
      Progress fig2_progress("reproduce: Fig. 2", fig2.runs, "runs", progress_options(o.progress));
      fig2_computed = run_fig2(fig2, {}, o.threads, [&](int n) { fig2_progress.update(n, ""); });
    } catch (const Interrupted&) {
      return stop_interrupted("during Fig. 2", "", 0);
    }
    const Fig2Result& fig2_result = *fig2_computed;
    std::vector<std::string> warnings = write_fig2(out / "fig2", fig2, {}, fig2_result);

    RunnerOptions ro;
    ro.threads = o.threads;
    ro.progress = o.progress;
    ro.label = "reproduce: runs";
    JobsOutcome outcome = execute_jobs(jobs, ro, o.resume, /*figures=*/false);
    for (auto& w : outcome.warnings) warnings.push_back(w);

    if (!outcome.complete) {
      std::ostringstream missing;
      for (size_t j = 0; j < jobs.size(); ++j) {
        const int n = jobs[j].spec.runs - static_cast<int>(outcome.runs[j].size());
        if (n > 0)
          missing << "  " << jobs[j].dir.lexically_relative(out).string() << ": " << n << " of " << jobs[j].spec.runs
                  << " runs missing\n";
      }
      return stop_interrupted("during the runs", missing.str(), outcome.computed);
    }
    for (size_t j = 0; j < jobs.size(); ++j) report_jobs[j].runs = std::move(outcome.runs[j]);

    ReportContext ctx;
    ctx.command_line = o.command_line;
    ctx.backend = o.backend;
    ctx.seed = o.seed;
    ctx.profile = profile;
    ctx.out = out;
    ctx.fig2 = &fig2_result;
    ctx.fig2_params = fig2;
    ctx.jobs = &report_jobs;
    ctx.computed = outcome.computed;
    ctx.reused = outcome.reused;
    ctx.threads = o.threads;
    ctx.fallback = fallback;
    {
      Progress figures("reproduce: figures", 2, "steps", progress_options(o.progress));
      figures.update(0, "the paper's figures");
      for (auto& w : write_paper_figures(ctx)) warnings.push_back(w);
      figures.update(1, "performance profiles");
      for (auto& w : report::write_performance_profiles(ctx)) warnings.push_back(w);
      figures.update(2, "");
      figures.finish();
    }
    if (interrupt_requested())
      return stop_interrupted("while drawing the figures", "  the figures and REPORT.md\n", outcome.computed);
    if (o.make_videos) {
      try {
        ctx.videos = o.make_videos(out);
      } catch (const std::exception& e) {
        warnings.push_back(std::string("videos were not rendered: ") + e.what());
      }
      if (interrupt_requested())  // the video being drawn was discarded; the report would lack it
        return stop_interrupted("while rendering the videos",
                                "  videos (" + std::to_string(ctx.videos.size()) + " made) and REPORT.md\n",
                                outcome.computed);
    }
    // every phase, the videos included
    ctx.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    ctx.warnings = warnings;
    write_report(ctx);
    write_gallery(ctx);
    write_status(out, "complete\n");
    for (const auto& w : warnings) std::cerr << "cipg: warning: " << w << '\n';
    std::cerr << "cipg: reproduction complete in " << static_cast<int>(ctx.wall_seconds + 0.5) << " s ("
              << outcome.computed << " runs computed, " << outcome.reused << " reused); see "
              << (out / "REPORT.md").string() << '\n';
    return 0;
  } catch (const OutputError& e) {
    mark_folder_failed(out, e.what());
    throw;
  }
}

}  // namespace cipg
