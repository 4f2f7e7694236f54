#pragma once
// The one factory through which executables, tests and benchmarks build environments, and the
// registry of (environment, backend) pairs behind it, which user code can add to at run time.

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"

namespace cipg {

class BatchEnvironment;
struct BatchOptions;

/// Builds a pair's own batch of `capacity` lanes like `prototype` (an environment the entry's make
/// built), or returns null when `prototype` is not of the kind it batches (envs/batch_env.h).
using BatchFactory = std::function<std::unique_ptr<BatchEnvironment>(const Environment& prototype, int capacity,
                                                                     const BatchOptions& options)>;

/// One registered (environment, backend) pair.
struct EnvironmentEntry {
  std::string id;
  std::string backend;
  std::string summary;
  std::function<std::unique_ptr<Environment>(const ParamMap&)> make;  ///< validates its parameters
  std::function<std::vector<ParamSpec>()> params;                     ///< parameters with defaults
  ParamMap noise_off;  ///< parameter values that make the dynamics deterministic
  /// Every parameter's value after applying `values` over the defaults, in binding order.
  std::function<std::vector<std::pair<std::string, std::string>>(const ParamMap&)> resolve;
  double sample_cost = 0;  ///< extra cost of one step relative to an analytic step, for the scheduler
  /// Work of one step under `values` relative to the defaults' (substeps x solver iterations), for
  /// the budget check; empty = 1. environment_entry fills it for parameter structs with `substeps`.
  std::function<double(const ParamMap&)> work_scale;
  /// The pair's own batch (a SIMD kernel over its rules, envs/simd_batch.h), or empty: the batch engine
  /// then steps one scalar environment per lane (make_batch_environment, envs/batch_env.h).
  BatchFactory make_batch;
  /// make_batch is a SIMD kernel of the analytic model, whose lanes agree with it to a few ulp; the
  /// evaluation engine runs such batches (make_simd_batch).
  bool batch_is_simd = false;
};

/// The pairs of the problems built into cipg_envs (every envs/<problem>/), in listing order; generated
/// from envs/CMakeLists.txt.
std::vector<EnvironmentEntry> builtin_environments();

/// The scheduler's and budget's cost of one step of `entry` under `values`, beyond an analytic
/// step at its defaults: sample_cost at the defaults, scaled with the work of a step (1e6 Bullet
/// substeps cost 1e5 times the default 10), so no parameter in range hides unbounded work.
double environment_step_cost(const EnvironmentEntry& entry, const ParamMap& values);

/// Every registered (environment, backend) pair, in listing order (references stay valid).
const std::deque<EnvironmentEntry>& environment_registry();
/// Adds an (environment, backend) pair; throws std::invalid_argument if the pair is taken or lacks
/// an id, backend or factory. Register before running experiments; a new id also needs a task
/// (tasks/task.h) to be run by experiments.
void register_environment(EnvironmentEntry entry);
/// Like register_environment, but the entry is listed right after the other backends of its id, so
/// the listing order does not depend on the order in which backend libraries register (the physics
/// backends use it: envs/bullet/registry.h, envs/box2d/registry.h). Call it before holding
/// references into environment_registry(): moving an entry within the deque invalidates them.
void register_environment_beside_its_id(EnvironmentEntry entry);

/// An entry for a parameter struct `Params` (with bind(ParamList&)) and an environment class `Env`
/// constructible from it: make, params and resolve are filled in.
template <class Params, class Env>
EnvironmentEntry environment_entry(std::string id, std::string backend, std::string summary, ParamMap noise_off = {}) {
  EnvironmentEntry e;
  e.noise_off = std::move(noise_off);
  e.id = id;
  e.backend = backend;
  e.summary = std::move(summary);
  const std::string origin = id + " (" + backend + ")";
  e.make = [origin](const ParamMap& values) -> std::unique_ptr<Environment> {
    return std::make_unique<Env>(make_params<Params>(values, origin));
  };
  e.resolve = [origin](const ParamMap& values) {
    Params params = make_params<Params>(values, origin);
    ParamList list;
    params.bind(list);
    return list.ordered_values();
  };
  e.params = [] {
    Params defaults;
    ParamList list;
    defaults.bind(list);
    return list.specs();
  };
  if constexpr (requires(const Params& q) { q.substeps; }) {
    e.work_scale = [origin](const ParamMap& values) {
      const Params p = make_params<Params>(values, origin), d;
      double scale = static_cast<double>(p.substeps) / static_cast<double>(d.substeps > 0 ? d.substeps : 1);
      if constexpr (requires(const Params& q) { q.velocity_iterations + q.position_iterations; })
        scale *= (1.0 + p.velocity_iterations + p.position_iterations) / (1.0 + d.velocity_iterations + d.position_iterations);
      if constexpr (requires(const Params& q) { q.solver_iterations; })
        scale *= (1.0 + p.solver_iterations) / (1.0 + d.solver_iterations);
      return scale;
    };
  }
  return e;
}

/// Builds environment `id` on `backend` with `params` applied over the defaults; an unknown id,
/// backend or parameter is an InputError listing the valid choices.
std::unique_ptr<Environment> make_environment(std::string_view id, std::string_view backend = "analytic",
                                              const ParamMap& params = {});

/// The entry of (id, backend), or null when the pair is not registered.
const EnvironmentEntry* lookup_environment(std::string_view id, std::string_view backend);
/// The entry of (id, backend); throws InputError like make_environment.
const EnvironmentEntry& find_environment(std::string_view id, std::string_view backend);

/// Registered environment ids, without repetition.
std::vector<std::string> environment_ids();
/// Registered backends of environment `id`.
std::vector<std::string> environment_backends(std::string_view id);

}  // namespace cipg
