// Reliability v3 on the real executable, the folder classes: STATUS final after any failure and a
// failed merge redone (class 9), crafted folders whose files are FIFOs or devices (class 10),
// messages naming the real cause (class 12), and the smaller ones (class 13): gnuplot temporaries,
// warnings and quoting, a run inside a folder another process holds, the command line in
// REPORT.md, `sweep merge -q`, oversized run numbers, an unknown GALLIUM_DRIVER.
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "core/io.h"
#include "core/output_folder.h"
#include "experiments/plot.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::read_text;
using testing::run_cipg;
using testing::run_command;
using Clock = std::chrono::steady_clock;

std::string sh_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// `cipg ARGS` under a file-size limit of `kib` KiB (SIGXFSZ ignored, so a write past it fails with
// EFBIG, "file too large": a write fault at a point set by the data written).
testing::CommandResult run_cipg_with_file_limit(const std::vector<std::string>& args, int kib) {
  std::string command = "trap '' XFSZ; ulimit -f " + std::to_string(kib * 2) + "; exec " + sh_quote(CIPG_EXE);
  for (const auto& a : args) command += " " + sh_quote(a);
  return run_command({"sh", "-c", command});
}

// Every STATUS file under `dir`, none of which may say "running" once cipg has exited.
void expect_no_running_status(const fs::path& dir, const std::string& what) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename() == "STATUS") {
      EXPECT_NE(read_text(e.path()), "running\n") << what << ": " << e.path();
    }
}

// The computed results of two sweep folders (cells.csv and every cell's raw.csv) are the same
// bytes; summary.csv is left out, its CPU-time columns are measured, not computed.
void expect_same_sweep_results(const fs::path& a, const fs::path& b, const std::string& what) {
  EXPECT_EQ(read_text(a / "cells.csv"), read_text(b / "cells.csv")) << what;
  int cells = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    if (e.path().filename().string().rfind("cell_", 0) != 0) continue;
    ++cells;
    const fs::path raw = e.path().filename() / "raw.csv";
    EXPECT_EQ(read_text(a / raw), read_text(b / raw)) << what << ": " << raw;
  }
  EXPECT_EQ(cells, 3) << what;
}

const char* kSweep = R"(env = "chain"
algorithm = "c-pg"
runs = 3
iterations = 2
seed = 4
samples_per_iteration = 200

[sweep.grid]
critic_xi = [1e-4, 1e-3, 1e-2]
)";

// Class 9: a write fault at every size bound from 1 KiB up: the sweep's and every cell's STATUS
// are final (never "running"), and the same command with --resume finishes it.
TEST(FinalStatus, EveryWriteFaultOfASweepLeavesAFinalStatusAndResumes) {
  const std::string dir = make_temp_dir("final_status_sweep");
  std::ofstream(dir + "/s.toml") << kSweep;
  const auto reference = run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/ref", "--no-figures", "-q"});
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  int failures = 0;
  for (int kib : {1, 2, 3, 4, 6, 8, 12}) {
    const std::string out = dir + "/f" + std::to_string(kib);
    const auto r = run_cipg_with_file_limit({"sweep", dir + "/s.toml", "-o", out, "--no-figures", "-q"}, kib);
    if (r.exit_code == 0) continue;  // nothing this large to write
    ++failures;
    EXPECT_EQ(r.exit_code, 1) << kib << " KiB: " << r.err;
    EXPECT_NE(r.err.find("file too large"), std::string::npos) << r.err;
    expect_no_running_status(out, std::to_string(kib) + " KiB");
    const auto resumed = run_cipg({"sweep", dir + "/s.toml", "-o", out, "--no-figures", "-q", "--resume"});
    EXPECT_EQ(resumed.exit_code, 0) << kib << " KiB: " << resumed.err;
    expect_same_sweep_results(dir + "/ref", out, std::to_string(kib) + " KiB");
  }
  EXPECT_GT(failures, 2);
  fs::remove_all(dir);
}

// Class 9: a merge stopped by a write fault leaves a final STATUS, and the same merge redone into
// the same folder finishes it (it was refused as "already holds results").
TEST(FinalStatus, AFailedMergeLeavesAFinalStatusAndCanBeRedone) {
  const std::string dir = make_temp_dir("final_status_merge");
  std::ofstream(dir + "/s.toml") << kSweep;
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "--shard", std::to_string(i) + "/2", "-o",
                        dir + "/part" + std::to_string(i), "--no-figures", "-q"})
                  .exit_code,
              0);
  const std::vector<std::string> merge = {"sweep", "merge", "-q", dir + "/merged", dir + "/part0", dir + "/part1",
                                          "--no-figures"};
  const auto failed = run_cipg_with_file_limit(merge, 2);
  ASSERT_EQ(failed.exit_code, 1) << failed.err;
  EXPECT_NE(failed.err.find("file too large"), std::string::npos) << failed.err;
  expect_no_running_status(dir + "/merged", "merge");
  EXPECT_EQ(read_text(dir + "/merged/STATUS").rfind("incomplete: stopped by an error: ", 0), 0u)
      << read_text(dir + "/merged/STATUS");
  const auto again = run_cipg(merge);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(read_text(dir + "/merged/STATUS"), "complete: 3 cells, 9 runs\n");
  const auto reference = run_cipg({"sweep", dir + "/s.toml", "-o", dir + "/ref", "--no-figures", "-q"});
  ASSERT_EQ(reference.exit_code, 0);
  expect_same_sweep_results(dir + "/ref", dir + "/merged", "merge");
  // a folder of anything else is still refused
  fs::create_directories(dir + "/other");
  std::ofstream(dir + "/other/x") << "x";
  const auto other = run_cipg({"sweep", "merge", dir + "/other", dir + "/part0", dir + "/part1"});
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_NE(other.err.find("already holds results"), std::string::npos) << other.err;
  fs::remove_all(dir);
}

const std::vector<std::string> kTinyRun = {"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "2",
                                           "-s", "iterations=2", "-j", "1", "-q"};

// Class 10: config.toml or a run record that is a FIFO blocked forever; a config.toml that is
// /dev/zero was read without a limit (607 MB in 42 s). Each is refused at once, exit 2.
TEST(CraftedFolders, FifosAndDevicesAmongAFoldersFilesAreRefusedBeforeReading) {
  const std::string dir = make_temp_dir("crafted");
  auto run = kTinyRun;
  run.insert(run.end(), {"-o", dir + "/x"});
  ASSERT_EQ(run_cipg(run).exit_code, 0);
  auto resume = run;
  resume.push_back("--resume");
  const auto refused_fast = [&](const std::string& what, const std::string& kind) {
    const auto t0 = Clock::now();
    const auto r = run_cipg(resume);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    EXPECT_EQ(r.exit_code, 2) << what << ": " << r.err;
    EXPECT_NE(r.err.find(kind + ", not a regular file"), std::string::npos) << what << ": " << r.err;
    EXPECT_LT(seconds, 20) << what;
  };
  const std::string config = dir + "/x/config.toml", saved = read_text(config);
  fs::remove(config);
  fs::create_symlink("/dev/zero", config);
  refused_fast("config.toml -> /dev/zero", "is a character device");
  fs::remove(config);
  ASSERT_EQ(::mkfifo(config.c_str(), 0644), 0);
  refused_fast("config.toml as a FIFO", "is a FIFO");
  fs::remove(config);
  std::ofstream(config) << saved;
  const std::string record = dir + "/x/runs/run_001.json";
  fs::remove(record);
  ASSERT_EQ(::mkfifo(record.c_str(), 0644), 0);
  refused_fast("a run record as a FIFO", "is a FIFO");
  fs::remove_all(dir);
}

// Class 12: a read that fails for a reason of the machine (EMFILE here; EIO alike) names that
// reason and is the machine's fault (OutputError, exit 1), not "missing or not permitted" (exit 2).
TEST(Messages, AReadFailureNamesTheSystemsReason) {
  const std::string dir = make_temp_dir("emfile");
  std::ofstream(dir + "/f.txt") << "text";
  const pid_t pid = ::fork();
  if (pid == 0) {
    rlimit r{};
    ::getrlimit(RLIMIT_NOFILE, &r);
    const int lowest_free = ::open("/dev/null", O_RDONLY);  // the descriptor the next open would get
    ::close(lowest_free);
    const rlim_t saved = r.rlim_cur;
    r.rlim_cur = static_cast<rlim_t>(lowest_free);  // so the next open fails with EMFILE
    ::setrlimit(RLIMIT_NOFILE, &r);
    try {
      read_file(dir + "/f.txt", "record");
      _exit(1);
    } catch (const OutputError& e) {
      // descriptors back first: UBSan's vptr check of e.what() probes memory through a pipe
      r.rlim_cur = saved;
      ::setrlimit(RLIMIT_NOFILE, &r);
      _exit(std::string(e.what()).find("too many open files") != std::string::npos ? 0 : 2);
    } catch (...) {
      _exit(3);
    }
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "child status " << status;
  try {
    read_file(dir + "/missing.txt", "record");
    ADD_FAILURE() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file or directory"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// Class 12: `rollout --env acrobot --state` demanded at least the observation's 6 values and at
// most the state's 4; the state is 4 values.
TEST(Messages, TheAcrobotStateIsItsFourValues) {
  const auto ok = run_cipg({"rollout", "--env", "acrobot", "--state", "0.1,-0.2,0,0.5", "--actions", "1*2"});
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out.find("0,0.1,-0.2,0,0.5"), ok.out.find('\n') + 1) << ok.out;
  const auto three = run_cipg({"rollout", "--env", "acrobot", "--state", "0,0,0", "--actions", "1"});
  EXPECT_EQ(three.exit_code, 2);
  EXPECT_NE(three.err.find("has 3 values; expected 4 (theta1,theta2,dtheta1,dtheta2)"), std::string::npos) << three.err;
  // the pendulum may still leave out the cart (2 to 4 values)
  EXPECT_EQ(run_cipg({"rollout", "--env", "pendulum", "--state", "0.1,0", "--actions", "1"}).exit_code, 0);
}

// Class 13: gnuplot temporaries of a killed process in a figure folder are removed by the next
// figure written there (they stayed in reproduce's figures/ after kill -9).
TEST(Figures, StaleGnuplotTemporariesAreRemovedAndWarningsAreFailures) {
  const std::string dir = make_temp_dir("figures_stale");
  const std::string stale = dir + "/.fig.png.tmp.999999999.1000000003";  // a pid no process has
  std::ofstream(stale) << "half an image";
  Figure f;
  f.title = "t";
  Series s;
  s.title = "curve";
  s.x = {0, 1, 2};
  s.y = {1, 2, 3};
  f.series.push_back(s);
  std::string error;
  ASSERT_TRUE(write_figure(f, fs::path(dir) / "fig", &error)) << error;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(dir + "/fig.png"));

  // a warning (a data file gnuplot could not open: the figure lacks a curve) is a failure
  fs::create_directories(dir + "/bin");
  const std::string real = testing::find_on_path("gnuplot");
  std::ofstream(dir + "/bin/gnuplot") << "#!/bin/sh\necho '\"x.gp\" line 9: warning: Cannot find or open file \"x.dat\"' >&2\n"
                                      << "exec '" << real << "' \"$@\"\n";
  fs::permissions(dir + "/bin/gnuplot", fs::perms::owner_all);
  const std::string path = std::getenv("PATH");
  ::setenv("PATH", (dir + "/bin:" + path).c_str(), 1);
  const std::string before = read_text(dir + "/fig.png");
  f.series[0].y = {3, 2, 1};
  const bool drawn = write_figure(f, fs::path(dir) / "fig", &error);
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_FALSE(drawn);
  EXPECT_NE(error.find("warning: Cannot find or open file"), std::string::npos) << error;
  EXPECT_EQ(read_text(dir + "/fig.png"), before) << "the previous figure was replaced";
  // gnuplot widening an empty range (one point, a constant curve) is no failure
  Figure flat = f;
  flat.series[0].x = {0};
  flat.series[0].y = {0.5};
  EXPECT_TRUE(write_figure(flat, fs::path(dir) / "flat", &error)) << error;
  fs::remove_all(dir);
}

// Class 13: `run --resume` into an experiment folder inside a folder another cipg process holds (a
// running reproduction or sweep) is refused; it was accepted, two processes writing one folder.
TEST(FolderLocks, ARunInsideAFolderAnotherProcessHoldsIsRefused) {
  const std::string dir = make_temp_dir("nested_lock");
  auto run = kTinyRun;
  run.insert(run.end(), {"-o", dir + "/outer/exp"});
  ASSERT_EQ(run_cipg(run).exit_code, 0);
  run.push_back("--resume");
  {
    const FolderLock outer(dir + "/outer");  // this test process plays the running reproduction
    const auto r = run_cipg(run);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("in use by another cipg process (pid " + std::to_string(::getpid()) + ")"), std::string::npos)
        << r.err;
  }
  EXPECT_EQ(run_cipg(run).exit_code, 0);
  fs::remove_all(dir);
}

// Class 13: a backtick in -o ended REPORT.md's code span of the command line and left the rest
// (here an HTML tag) as raw Markdown.
TEST(Report, TheCommandLineIsOneCodeSpanWhateverItHolds) {
  const std::string dir = make_temp_dir("report_command");
  const std::string out = dir + "/r`x``<b>bold</b>";
  const auto r = run_cipg({"reproduce", "--profile", "tiny", "--no-videos", "-q", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string report = read_text(out + "/REPORT.md");
  const size_t at = report.find("- command: ");
  ASSERT_NE(at, std::string::npos);
  const std::string line = report.substr(at + 11, report.find('\n', at) - at - 11);
  // fenced by three backticks (the text's longest run is two), with the text inside verbatim
  EXPECT_EQ(line.substr(0, 4), "``` ") << line;
  EXPECT_EQ(line.substr(line.size() - 4), " ```") << line;
  EXPECT_NE(line.find(out), std::string::npos) << line;
  fs::remove_all(dir);
}

// Class 13: `sweep merge` refused -q; a policy file's run number beyond int was truncated; an
// unknown GALLIUM_DRIVER crashed inside Mesa (SIGSEGV).
TEST(Messages, MergeQuietOversizedRunNumbersAndAnUnknownGalliumDriver) {
  const std::string dir = make_temp_dir("small_messages");
  const auto merge = run_cipg({"sweep", "merge", "-q", dir + "/m", dir + "/none"});
  EXPECT_EQ(merge.exit_code, 2);
  EXPECT_NE(merge.err.find("is not a sweep folder"), std::string::npos) << merge.err;

  auto run = kTinyRun;
  run.insert(run.end(), {"-o", dir + "/x"});
  ASSERT_EQ(run_cipg(run).exit_code, 0);
  const std::string policy = read_text(dir + "/x/policies/run_001.json");
  for (const std::string bad : {"4294967297", "1.5", "-1"}) {
    // the run number replaced by hand (std::regex: GCC 12's false maybe-uninitialized under the sanitizers)
    const std::string key = "\"run\": 1";
    const size_t at = policy.find(key);
    ASSERT_NE(at, std::string::npos) << policy;
    std::string text = policy;
    text.replace(at, key.size(), "\"run\": " + bad);
    ASSERT_NE(text, policy);
    std::ofstream(dir + "/p.json") << text;
    const auto r = run_cipg({"rollout", "--env", "chain", "--policy", dir + "/p.json"});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_NE(r.err.find("run = " + bad + " is not an integer in [0, 2147483647]"), std::string::npos) << r.err;
  }

  const auto gallium = run_command({"env", "GALLIUM_DRIVER=nonexistent", CIPG_EXE, "render", "--env", "chain", "--state",
                                    "10", "--actions", "1*2", "--out", dir + "/v.gif"});
  EXPECT_EQ(gallium.exit_code, 2) << gallium.err;
  EXPECT_NE(gallium.err.find("GALLIUM_DRIVER='nonexistent' names no driver"), std::string::npos) << gallium.err;
  EXPECT_FALSE(fs::exists(dir + "/v.gif"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
