#include "experiments/runner.h"

#include <algorithm>
#include <chrono>
#include <mutex>
#include <exception>
#include <numeric>
#include <thread>

#include "core/progress.h"
#include "core/thread_pool.h"

namespace cipg {

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

double estimated_cost(const ExperimentSpec& spec) {
  const Task& task = spec.task();
  // the engine's cost of a step at these parameters (substeps and solver iterations count)
  const double engine = environment_step_cost(spec.environment(), spec.env_params);
  const double per_sample = 1.0 + spec.algorithm_entry().cost_per_feature * task.cost.features + engine;
  // an evaluation step (features, policy, step) costs about 0.2 analytic training samples plus the engine's step
  const double eval_steps = spec.evaluation.max_steps > 0 ? std::min<double>(spec.evaluation.max_steps, task.cost.eval_steps)
                                                          : task.cost.eval_steps;
  return spec.iterations * (spec.protocol.samples_per_iteration * per_sample +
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
  Progress progress(options.label.empty() ? "runs" : options.label, static_cast<long long>(tasks.size()), "runs",
                    progress_options(options.progress));
  auto report = [&](const std::string& detail) {
    progress.update(static_cast<long long>(completed), detail, total_cost > 0 ? done_cost / total_cost : -1);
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
          [&](const IterationMetrics& m) {
            std::lock_guard<std::mutex> g(lock);
            if (options.on_iteration) options.on_iteration(i, m);
            if (m.iteration == 0) return;  // the initial policy's evaluation: no training credited
            done_cost += per_iteration;
            credited += per_iteration;
            report(task.spec->name() + " run " + std::to_string(task.run) + " iteration " +
                   std::to_string(m.iteration) + "/" + std::to_string(task.spec->iterations));
          },
          evaluation_threads);
      std::lock_guard<std::mutex> g(lock);
      if (!complete) return;  // abandoned on interrupt: not delivered
      done_cost += cost[i] - credited;
      ++completed;
      on_done(i, std::move(r));
      report(task.spec->name() + " run " + std::to_string(task.run) + " finished");
    }
  };
  const int threads = std::min<int>(resolve_threads(options.threads), static_cast<int>(std::max<size_t>(1, tasks.size())));
  run_workers(threads, work, request_interrupt);  // on an error, ~Progress ends the line
  progress.finish(interrupt_requested() ? "interrupted" : "");
  return completed;
}

}  // namespace cipg
