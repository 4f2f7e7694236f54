#include "tests/cli_harness.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace cipg::testing {
namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

int spawn_command(const std::vector<std::string>& argv, const std::string& out_path, const std::string& err_path) {
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    std::vector<std::string> copy = argv;
    std::vector<char*> args;
    for (auto& a : copy) args.push_back(a.data());
    args.push_back(nullptr);
    if (!freopen(out_path.c_str(), "w", stdout) || !freopen(err_path.c_str(), "w", stderr)) _exit(127);
    execvp(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so the group exists before the caller signals it
  return pid;
}

int wait_command(int pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

CommandResult run_command(const std::vector<std::string>& argv) {
  const std::string dir = make_temp_dir("cli_run");
  const std::string out_path = dir + "/stdout", err_path = dir + "/stderr";
  CommandResult r;
  r.exit_code = wait_command(spawn_command(argv, out_path, err_path));
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  std::filesystem::remove_all(dir);
  return r;
}

BackgroundRun start_cipg(const std::vector<std::string>& args) {
  BackgroundRun run;
  run.dir = make_temp_dir("cli_background");
  run.out_path = run.dir + "/stdout";
  run.err_path = run.dir + "/stderr";
  std::vector<std::string> argv = {CIPG_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  run.pid = spawn_command(argv, run.out_path, run.err_path);
  return run;
}

CommandResult wait_cipg(const BackgroundRun& run) {
  CommandResult r;
  r.exit_code = wait_command(run.pid);
  r.out = slurp(run.out_path);
  r.err = slurp(run.err_path);
  std::filesystem::remove_all(run.dir);
  return r;
}

CommandResult run_cipg(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {CIPG_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_command(argv);
}

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::filesystem::path candidate = std::filesystem::path(dir.empty() ? "." : dir) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

std::string read_text(const std::filesystem::path& path) { return slurp(path.string()); }

std::string make_temp_dir(const std::string& name) {
  static int counter = 0;
  const auto base = std::filesystem::temp_directory_path() /
                    ("cipg_test_" + std::to_string(getpid()) + "_" + name + "_" + std::to_string(counter++));
  std::filesystem::remove_all(base);
  std::filesystem::create_directories(base);
  return base.string();
}

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream ls(line);
    while (std::getline(ls, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

}  // namespace cipg::testing
