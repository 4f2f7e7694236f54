#include "tests/cli_harness.h"

#include <sys/wait.h>
#include <unistd.h>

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

BackgroundRun start_cipg(const std::vector<std::string>& args) {
  BackgroundRun run;
  run.dir = make_temp_dir("cli_run");
  run.out_path = run.dir + "/stdout";
  run.err_path = run.dir + "/stderr";
  const std::string& out_path = run.out_path;
  const std::string& err_path = run.err_path;
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string exe = CIPG_EXE;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!freopen(out_path.c_str(), "w", stdout) || !freopen(err_path.c_str(), "w", stderr)) _exit(127);
    execv(exe.c_str(), argv.data());
    _exit(127);
  }
  run.pid = pid;
  return run;
}

CommandResult wait_cipg(const BackgroundRun& run) {
  int status = 0;
  waitpid(run.pid, &status, 0);
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(run.out_path);
  r.err = slurp(run.err_path);
  std::filesystem::remove_all(run.dir);
  return r;
}

CommandResult run_cipg(const std::vector<std::string>& args) { return wait_cipg(start_cipg(args)); }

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
