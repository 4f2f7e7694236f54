#pragma once
// The one factory through which executables, tests and benchmarks build environments.

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"

namespace cipg {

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
};

/// Every registered (environment, backend) pair, in listing order.
const std::vector<EnvironmentEntry>& environment_registry();

/// Builds environment `id` on `backend` with `params` applied over the defaults; an unknown id,
/// backend or parameter is an InputError listing the valid choices.
std::unique_ptr<Environment> make_environment(std::string_view id, std::string_view backend = "analytic",
                                              const ParamMap& params = {});

/// The entry of (id, backend); throws InputError like make_environment.
const EnvironmentEntry& find_environment(std::string_view id, std::string_view backend);

/// Registered environment ids, without repetition.
std::vector<std::string> environment_ids();
/// Registered backends of environment `id`.
std::vector<std::string> environment_backends(std::string_view id);

}  // namespace cipg
