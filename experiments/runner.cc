#include "experiments/runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <exception>
#include <numeric>
#include <thread>

#include "core/thread_pool.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {
namespace {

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

}  // namespace

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

double estimated_cost(const ExperimentSpec& spec) {
  const Task& task = find_task(spec.env);
  const double engine = find_environment(spec.env, spec.backend).sample_cost;
  const double per_sample = 1.0 + find_algorithm(spec.algorithm).cost_per_feature * task.cost.features + engine;
  // an evaluation step (features, policy, step) costs about 0.2 analytic training samples plus the engine's step
  const double eval_steps = spec.evaluation.max_steps > 0 ? std::min<double>(spec.evaluation.max_steps, task.cost.eval_steps)
                                                          : task.cost.eval_steps;
  return spec.iterations * (spec.algorithm_params.samples_per_iteration * per_sample +
                            spec.evaluation.episodes * eval_steps * (0.2 + engine));
}

size_t run_tasks(const std::vector<RunTask>& tasks, const RunnerOptions& options,
                 const std::function<void(size_t, RunResult&&)>& on_done) {
  std::vector<size_t> order(tasks.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> cost(tasks.size());
  for (size_t i = 0; i < tasks.size(); ++i) cost[i] = estimated_cost(*tasks[i].spec);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return cost[a] > cost[b]; });
  const double total_cost = std::accumulate(cost.begin(), cost.end(), 0.0);

  // cores beyond one per run go to the evaluation episodes of environments without a SIMD batch
  const int evaluation_threads =
      std::max(1, resolve_threads(options.threads) / static_cast<int>(std::max<size_t>(1, tasks.size())));
  std::atomic<size_t> next{0};
  std::mutex lock;
  size_t completed = 0;
  double done_cost = 0;  // completed runs plus finished iterations of running ones (under lock)
  const bool draw = options.progress && isatty(STDERR_FILENO);
  const auto start = std::chrono::steady_clock::now();
  std::string current;

  auto redraw = [&] {
    if (!draw) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double eta = done_cost > 0 ? elapsed * (total_cost - done_cost) / done_cost : -1;
    std::fprintf(stderr, "\r\033[K%s runs %zu/%zu  %s  elapsed %s  remaining ~%s", options.label.c_str(), completed,
                 tasks.size(), current.c_str(), format_duration(elapsed).c_str(), format_duration(eta).c_str());
    std::fflush(stderr);
  };

  auto work = [&] {
    while (!interrupt_requested()) {
      const size_t slot = next.fetch_add(1);
      if (slot >= order.size()) return;
      const size_t i = order[slot];
      const RunTask& task = tasks[i];
      const double per_iteration = cost[i] / std::max(1, task.spec->iterations);
      double credited = 0;
      bool complete = false;
      RunResult r = run_experiment(
          *task.spec, task.run, [] { return !interrupt_requested(); }, &complete,
          [&](int it) {
            std::lock_guard<std::mutex> g(lock);
            done_cost += per_iteration;
            credited += per_iteration;
            current = task.spec->name() + " run " + std::to_string(task.run) + " iteration " + std::to_string(it) +
                      "/" + std::to_string(task.spec->iterations);
            redraw();
          },
          evaluation_threads);
      std::lock_guard<std::mutex> g(lock);
      if (!complete) return;  // abandoned on interrupt: not delivered
      done_cost += cost[i] - credited;
      ++completed;
      on_done(i, std::move(r));
      redraw();
    }
  };
  const int threads = std::min<int>(resolve_threads(options.threads), static_cast<int>(std::max<size_t>(1, tasks.size())));
  try {
    run_workers(threads, work, request_interrupt);
  } catch (...) {
    if (draw) std::fprintf(stderr, "\n");
    throw;
  }
  if (draw) std::fprintf(stderr, "\n");
  return completed;
}

}  // namespace cipg
