#pragma once
// Experiment configuration files (TOML): the resolved configuration an experiment folder holds as
// config.toml, and the files `cipg run --config` reads.

#include <filesystem>
#include <string>

#include "core/params.h"
#include "experiments/experiment.h"

namespace cipg {

/// The resolved configuration as TOML text (readable by load_experiment_config).
std::string experiment_config_toml(const ExperimentSpec& spec);
/// Reads an experiment configuration file (TOML); `overrides` (name -> text) win over the file.
/// Unknown keys, wrong types and bad values are InputErrors naming the file and key.
ExperimentSpec load_experiment_config(const std::filesystem::path& file, const ParamMap& env_overrides = {},
                                      const ParamMap& overrides = {});
/// Parses configuration text (as load_experiment_config; `origin` names it in errors).
ExperimentSpec parse_experiment_config(const std::string& text, const std::string& origin,
                                       const ParamMap& env_overrides = {}, const ParamMap& overrides = {});

}  // namespace cipg
