#pragma once
// Experiment configuration files (TOML): the resolved configuration an experiment folder holds as
// config.toml, and the files `cipg run --config` reads.

#include <cstdint>
#include <filesystem>
#include <string>

#include "core/params.h"
#include "experiments/experiment.h"

namespace cipg {

/// Largest configuration, sweep or policy file cipg reads: 16 MiB (its own are a few KiB).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{16} << 20;
/// Reads a whole input file of at most `max_bytes` bytes, reading no further than that (a device
/// such as /dev/zero, or a pipe, is refused once it passes the limit). Throws InputError naming
/// `what` and the path if it is missing, a folder, unreadable, or larger than `max_bytes`.
std::string read_input_file(const std::filesystem::path& path, const std::string& what,
                            std::uintmax_t max_bytes = kMaxInputFileBytes);

/// The resolved configuration as TOML text (readable by load_experiment_config).
std::string experiment_config_toml(const ExperimentSpec& spec);
/// Reads an experiment configuration file (TOML); `overrides` (name -> text) win over the file.
/// Unknown keys, wrong types and bad values are InputErrors naming the file and key. A seed is an
/// integer or, for any value (needed from 2^63 up), a string of its decimal digits.
ExperimentSpec load_experiment_config(const std::filesystem::path& file, const ParamMap& env_overrides = {},
                                      const ParamMap& overrides = {});
/// The experiment of a configuration file as far as it is known without its algorithm: env,
/// backend, runs, seed, the protocol, features and evaluation, and the algorithm's name (its own
/// parameters are skipped, and entries.algorithm is null). For reading results of an algorithm
/// not registered in this process, such as a Python agent's (`cipg compare`).
ExperimentSpec load_experiment_protocol(const std::filesystem::path& file);
/// Parses configuration text (as load_experiment_config; `origin` names it in errors).
ExperimentSpec parse_experiment_config(const std::string& text, const std::string& origin,
                                       const ParamMap& env_overrides = {}, const ParamMap& overrides = {});

}  // namespace cipg
