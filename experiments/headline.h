#pragma once
// The headline of a finished experiment folder, as printed at the end of `cipg run` and
// `cipg reproduce`: the task's metrics (episode length, success rate, value errors) after the last
// iteration, each as a mean and its 95% bootstrap interval over the runs used, from summary.csv.

#include <filesystem>
#include <string>

namespace cipg {

/// One line "<experiment> after <k> iterations (<n> runs): mean_steps 758 [702, 811], ..." for
/// the experiment folder `dir` (its config.toml and summary.csv); throws InputError if either is
/// missing or malformed.
std::string experiment_headline(const std::filesystem::path& dir);

}  // namespace cipg
