#pragma once
// Runs the real `cipg` executable for end-to-end tests.

#include <filesystem>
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

/// Runs `argv[0]` (a path, or a name looked up on PATH) with the rest as arguments and waits.
CommandResult run_command(const std::vector<std::string>& argv);

/// Starts `argv` in a new process group, its output going to `out_path` and `err_path`; returns
/// its pid (which is also the group id, for killing the whole group).
int spawn_command(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path);

/// Waits for a spawned process: its exit code, or 128 + the signal that killed it.
int wait_command(int pid);

/// Full path of executable `name` on PATH, or "" if there is none.
std::string find_on_path(const std::string& name);

/// A `cipg` process started in the background (stdout/stderr to files in a temp folder).
struct BackgroundRun {
  int pid = -1;
  std::string out_path, err_path, dir;
};
/// Starts `cipg` with `args` without waiting.
BackgroundRun start_cipg(const std::vector<std::string>& args);
/// Waits for a background run and collects its result.
CommandResult wait_cipg(const BackgroundRun& run);

/// The whole content of a file ("" if it cannot be read).
std::string read_text(const std::filesystem::path& path);

/// A fresh empty folder under the test temp directory.
std::string make_temp_dir(const std::string& name);

/// Splits CSV text into rows of fields.
std::vector<std::vector<std::string>> parse_csv(const std::string& text);

}  // namespace cipg::testing
