#pragma once
// Runs the real `cipg` executable for end-to-end tests.

#include <string>
#include <vector>

namespace cipg::testing {

/// Exit code and captured output of one run.
struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

/// Runs `cipg` with `args` (each passed as one argument) and waits for it.
CommandResult run_cipg(const std::vector<std::string>& args);

/// A `cipg` process started in the background (stdout/stderr to files in a temp folder).
struct BackgroundRun {
  int pid = -1;
  std::string out_path, err_path, dir;
};
/// Starts `cipg` with `args` without waiting.
BackgroundRun start_cipg(const std::vector<std::string>& args);
/// Waits for a background run and collects its result.
CommandResult wait_cipg(const BackgroundRun& run);

/// A fresh empty folder under the test temp directory.
std::string make_temp_dir(const std::string& name);

/// Splits CSV text into rows of fields.
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace cipg::testing
