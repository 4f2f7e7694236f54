// Reliability of signals and output folders, on the real executable:
// - SIGINT/SIGTERM are honoured inside long loops (training samples, evaluation episodes, rendered
//   frames, the video phase of reproduce): exit code 130 and STATUS "incomplete" within a bounded
//   time (the measured latency is in docs/determinism.md; the bound here is generous for loaded
//   machines);
// - a refused invocation writes nothing: a mismatched --resume, a folder of another kind, a folder
//   in use by another process (the folder lock of core/output_folder.h);
// - messages: `sweep merge` into a used folder does not suggest --resume; "reproduction complete in
//   N s" counts the video phase.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

#include "core/output_folder.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::read_text;
using testing::run_cipg;
using Clock = std::chrono::steady_clock;

constexpr double kExitBoundSeconds = 5;  // generous: the measured worst case is well under 0.5 s

struct Stopped {
  int exit_code = -1;        ///< -1: still running at the bound (then killed)
  double seconds = 0;        ///< from the signal to the exit
  std::string err;
};

// Sends `sig` to a background run and waits at most kExitBoundSeconds for it to exit.
Stopped signal_and_wait(const testing::BackgroundRun& bg, int sig) {
  Stopped s;
  const auto t0 = Clock::now();
  EXPECT_EQ(kill(bg.pid, sig), 0);
  int status = 0;
  while (true) {
    const pid_t r = waitpid(bg.pid, &status, WNOHANG);
    s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (r == bg.pid) {
      s.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      break;
    }
    if (s.seconds > kExitBoundSeconds) {
      kill(-bg.pid, SIGKILL);
      waitpid(bg.pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  s.err = read_text(bg.err_path);
  return s;
}

// Waits until `path` exists (the command is working), at most 180 s.
bool wait_for(const fs::path& path) {
  // 180 s: the tiny reproduction reaches its video phase after 229 runs (issue 27's sensitivity
  // rows and fifth reading); on 2 cores at load 18 that took over 60 s
  const auto deadline = Clock::now() + std::chrono::seconds(180);
  std::error_code ec;
  while (!fs::exists(path, ec)) {
    if (Clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

// Waits until process `pid` catches both SIGINT and SIGTERM (its SigCgt mask in /proc), at most
// 60 s: a signal sent earlier would meet the default action, not cipg's handler.
bool wait_for_stop_handlers(pid_t pid) {
  const auto deadline = Clock::now() + std::chrono::seconds(60);
  const unsigned long long wanted = (1ull << (SIGINT - 1)) | (1ull << (SIGTERM - 1));
  while (Clock::now() < deadline) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("SigCgt:", 0) == 0 && (std::stoull(line.substr(7), nullptr, 16) & wanted) == wanted) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

bool backend_built(const std::string& env, const std::string& backend) {
  return run_cipg({"run", "--env", env, "--backend", backend, "--algorithm", "cipg-rrc", "--list-params"}).exit_code == 0;
}

// Every file under `dir` (relative path -> content), to check that a refused command wrote nothing.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    files[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? read_text(e.path()) : "<dir>";
  return files;
}

// A run with one huge iteration (or evaluation) is stopped inside it by SIGINT and SIGTERM.
void expect_stops_inside_the_loop(const std::string& name, const std::vector<std::string>& args) {
  const std::string dir = make_temp_dir("signals_" + name);
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = dir + "/out" + std::to_string(sig);
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--no-progress", "-j", "1", "-o", out});
    const auto bg = testing::start_cipg(a);
    ASSERT_TRUE(wait_for(out + "/STATUS")) << name << ": never started: " << read_text(bg.err_path);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // well inside the loop
    const Stopped s = signal_and_wait(bg, sig);
    ASSERT_NE(s.exit_code, -1) << name << ": still running " << kExitBoundSeconds << " s after signal " << sig;
    EXPECT_EQ(s.exit_code, 130) << name << ": " << s.err;
    // the message names the signal and who sent it (this test process)
    const std::string cause = std::string(sig == SIGINT ? "SIGINT" : "SIGTERM") + " from process " + std::to_string(getpid());
    EXPECT_NE(s.err.find("cipg: interrupted by " + cause), std::string::npos) << s.err;
    EXPECT_EQ(read_text(out + "/STATUS").rfind("incomplete: 1 of 1 runs missing", 0), 0u) << read_text(out + "/STATUS");
    EXPECT_FALSE(fs::exists(out + "/runs/run_000.json"));
    std::printf("[ latency  ] %s, signal %d: %.3f s\n", name.c_str(), sig, s.seconds);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
}

TEST(Signals, HonouredInsideAHugeTrainingIteration) {
  expect_stops_inside_the_loop("pendulum-samples",
                               {"run", "--env", "pendulum", "--algorithm", "cipg-rrc", "--runs", "1", "--iterations", "1",
                                "-s", "samples_per_iteration=1000000000", "-s", "eval_episodes=1"});
}

TEST(Signals, HonouredInsideAHugeTrainingIterationOnBullet) {
  if (!backend_built("pendulum", "bullet")) GTEST_SKIP() << "the Bullet backend is not built";
  expect_stops_inside_the_loop("bullet-pendulum-samples",
                               {"run", "--env", "pendulum", "--backend", "bullet", "--algorithm", "cipg-rrc", "--runs",
                                "1", "--iterations", "1", "-s", "samples_per_iteration=1000000000", "-s",
                                "eval_episodes=1"});
}

// Inside one long step (issue 29): 1e6 Bullet substeps take about 10 s per step, and an interrupt
// was seen only at the next poll of the sample loop (1024 samples: hours). --force passes the
// budget check, which refuses such a run otherwise.
TEST(Signals, HonouredInsideALongSingleStepOnBullet) {
  if (!backend_built("pendulum", "bullet")) GTEST_SKIP() << "the Bullet backend is not built";
  expect_stops_inside_the_loop("bullet-pendulum-substeps",
                               {"run", "--env", "pendulum", "--backend", "bullet", "--algorithm", "cipg-rrc", "--runs",
                                "1", "--iterations", "1", "-p", "substeps=1000000", "-s", "eval_episodes=1", "--force"});
}

TEST(Signals, HonouredInsideALongSingleStepOnBox2d) {
  if (!backend_built("mountain_car", "box2d")) GTEST_SKIP() << "the Box2D backend is not built";
  expect_stops_inside_the_loop("box2d-car-substeps",
                               {"run", "--env", "mountain_car", "--backend", "box2d", "--algorithm", "cipg-rrc", "--runs",
                                "1", "--iterations", "1", "-p", "substeps=100000", "-p", "velocity_iterations=1000",
                                "-s", "eval_episodes=1", "--force"});
}

TEST(Signals, HonouredInsideAHugeEvaluationOnBox2d) {
  if (!backend_built("mountain_car", "box2d")) GTEST_SKIP() << "the Box2D backend is not built";
  // the initial policy's evaluation alone: 1e5 episodes of up to 1e5 steps
  expect_stops_inside_the_loop("box2d-car-evaluation",
                               {"run", "--env", "mountain_car", "--backend", "box2d", "--algorithm", "cipg-rrc", "--runs",
                                "1", "--iterations", "1", "-s", "eval_episodes=100000", "-s", "eval_max_steps=100000"});
}

TEST(Signals, HonouredWhileRenderingALongEpisode) {
  const std::string dir = make_temp_dir("signals_render");
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = dir + "/long" + std::to_string(sig) + ".mp4";
    const auto bg = testing::start_cipg({"render", "--env", "mountain_car", "--actions", "1*100000", "-p",
                                         "max_episode_steps=100000", "--max-steps", "100000", "-o", out});
    // working once its temporary video exists
    const auto deadline = Clock::now() + std::chrono::seconds(60);
    bool started = false;
    while (!started && Clock::now() < deadline) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(dir, ec))
        started = started || e.path().filename().string().find(".tmp.") != std::string::npos;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(started) << read_text(bg.err_path);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const Stopped s = signal_and_wait(bg, sig);
    ASSERT_NE(s.exit_code, -1) << "render still running " << kExitBoundSeconds << " s after signal " << sig;
    EXPECT_EQ(s.exit_code, 130) << s.err;
    EXPECT_NE(s.err.find("interrupted"), std::string::npos) << s.err;
    EXPECT_FALSE(fs::exists(out));
    std::printf("[ latency  ] render, signal %d: %.3f s\n", sig, s.seconds);
    std::fflush(stdout);
  }
  for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
  fs::remove_all(dir);
}

// SIGINT or SIGTERM while a huge sweep is planned (1e5 random cells, each resolved from TOML before
// anything runs): exit 130 within the bound, "interrupted while planning", nothing written.
TEST(Signals, HonouredWhilePlanningAHugeSweep) {
  const std::string dir = make_temp_dir("signals_planning");
  const std::string spec = dir + "/huge.toml";
  std::ofstream(spec) << "env = \"chain\"\nalgorithm = \"c-pg\"\nruns = 1\niterations = 1\n"
                         "samples_per_iteration = 10\neval_episodes = 0\n"
                         "[sweep.random]\nsamples = 100000\nseed = 1\n[sweep.random.uniform]\nbeta0 = [0.01, 1.0]\n";
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = dir + "/out" + std::to_string(sig);
    const auto bg = testing::start_cipg({"sweep", spec, "--no-progress", "-j", "1", "-o", out});
    // Planning takes seconds (below); under load the process may need most of a second to get
    // there, so wait for its handlers rather than for a fixed time.
    ASSERT_TRUE(wait_for_stop_handlers(bg.pid)) << read_text(bg.err_path);
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const Stopped s = signal_and_wait(bg, sig);
    ASSERT_NE(s.exit_code, -1) << "sweep still planning " << kExitBoundSeconds << " s after signal " << sig;
    EXPECT_EQ(s.exit_code, 130) << s.err;
    EXPECT_NE(s.err.find("cipg: interrupted while planning the sweep; nothing was written"), std::string::npos)
        << "signal " << sig << ": " << s.err;
    EXPECT_FALSE(fs::exists(out)) << "an interrupted plan wrote " << out;
    std::printf("[ latency  ] sweep planning, signal %d: %.3f s\n", sig, s.seconds);
    std::fflush(stdout);
  }
  fs::remove_all(dir);
}

// SIGINT in the video phase of reproduce: 130 and STATUS "incomplete", not 0 and "complete" with
// half the videos; --resume then finishes, and its "complete in N s" counts the videos.
TEST(Signals, HonouredInTheVideoPhaseOfReproduce) {
  const std::string dir = make_temp_dir("signals_videos");
  const std::string out = dir + "/r";
  const std::vector<std::string> args = {"reproduce", "--profile", "tiny", "--no-progress", "-o", out};
  const auto bg = testing::start_cipg(args);
  ASSERT_TRUE(wait_for(out + "/videos")) << read_text(bg.err_path);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const Stopped s = signal_and_wait(bg, SIGINT);
  ASSERT_NE(s.exit_code, -1) << "reproduce still running " << kExitBoundSeconds << " s after SIGINT";
  EXPECT_EQ(s.exit_code, 130) << s.err;
  EXPECT_NE(s.err.find("cipg: interrupted (SIGINT from process " + std::to_string(getpid())), std::string::npos) << s.err;
  const std::string status = read_text(out + "/STATUS");
  EXPECT_EQ(status.rfind("incomplete: interrupted while rendering the videos", 0), 0u) << status;
  EXPECT_FALSE(fs::exists(out + "/REPORT.md"));
  std::printf("[ latency  ] reproduce video phase, SIGINT: %.3f s\n", s.seconds);
  std::fflush(stdout);

  auto again = args;
  again.push_back("--resume");
  const auto t0 = Clock::now();
  const auto r = run_cipg(again);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(out + "/STATUS"), "complete\n");
  // std::regex is avoided: GCC 12 warns (maybe-uninitialized, an error here) inside <regex> under the sanitizers
  const std::string key = "reproduction complete in ";
  const size_t at = r.err.find(key);
  ASSERT_NE(at, std::string::npos) << r.err;
  const double reported = std::stod(r.err.substr(at + key.size()));
  // nothing is computed on resume: the videos are most of the wall time, so a message that counts
  // them reports at least half of it (slack for start-up and reading the records under sanitizers)
  EXPECT_GE(reported + 2.0, 0.5 * wall) << r.err;
  int videos = 0;
  for (const auto& e : fs::directory_iterator(out + "/videos")) videos += e.path().extension() == ".mp4" ? 1 : 0;
  EXPECT_EQ(videos, 4);  // chain, pendulum, mountain car, the pendulum under iteration-clock-greedy (analytic)
  fs::remove_all(dir);
}

// --- nothing written by a refused invocation ------------------------------------------------------

std::vector<std::string> chain_run(const std::string& out, const std::string& iterations = "2") {
  return {"run", "--env", "chain", "--algorithm", "cipg-rrc", "--runs", "2", "--iterations", iterations, "-s",
          "samples_per_iteration=100", "--no-progress", "-o", out};
}

TEST(OutputFolders, AMismatchedResumeWritesNothing) {
  const std::string dir = make_temp_dir("folders_mismatch");
  const std::string out = dir + "/run";
  ASSERT_EQ(run_cipg(chain_run(out)).exit_code, 0);
  const auto before = snapshot(out);
  auto changed = chain_run(out, "3");
  changed.push_back("--resume");
  const auto r = run_cipg(changed);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("cannot resume into '" + out + "': its config.toml differs"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(out), before);
  fs::remove_all(dir);
}

TEST(OutputFolders, AReproductionWhoseExperimentChangedIsNotTouched) {
  const std::string dir = make_temp_dir("folders_reproduce_mismatch");
  const std::string out = dir + "/r";
  const std::vector<std::string> args = {"reproduce", "--profile", "tiny", "--no-progress", "--no-videos", "-o", out};
  ASSERT_EQ(run_cipg(args).exit_code, 0);
  {  // as if the experiment's protocol had changed since: its config differs from this invocation's
    std::ofstream(out + "/chain-analytic-cipg-rrc/config.toml", std::ios::app) << "# changed\n";
  }
  const auto before = snapshot(out);
  auto again = args;
  again.push_back("--resume");
  const auto r = run_cipg(again);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the configuration of chain-analytic-cipg-rrc differs"), std::string::npos) << r.err;
  EXPECT_EQ(snapshot(out), before);  // STATUS still "complete", fig2/ untouched
  EXPECT_EQ(read_text(out + "/STATUS"), "complete\n");
  fs::remove_all(dir);
}

TEST(OutputFolders, FoldersOfAnotherKindAreRefused) {
  const std::string dir = make_temp_dir("folders_kind");
  const std::string run_dir = dir + "/run";
  ASSERT_EQ(run_cipg(chain_run(run_dir)).exit_code, 0);
  const std::string fake_reproduction = dir + "/reproduction";
  fs::create_directories(fake_reproduction);
  std::ofstream(fake_reproduction + "/reproduce.toml") << "# cipg reproduce invocation\nprofile = \"tiny\"\n";
  const std::string fig2 = dir + "/fig2";
  ASSERT_EQ(run_cipg({"figure", "fig2", "-s", "runs=2", "-s", "samples=200", "-o", fig2}).exit_code, 0);

  struct Case {
    std::vector<std::string> args;
    std::string folder, message;
  };
  const std::vector<Case> cases = {
      {{"reproduce", "--profile", "tiny", "--no-progress", "--no-videos", "--resume", "-o", run_dir}, run_dir,
       "reproduce: output folder '" + run_dir + "' is a run folder"},
      {{"reproduce", "--profile", "tiny", "--no-progress", "--no-videos", "-o", fig2}, fig2,
       "reproduce: output folder '" + fig2 + "' is a Fig. 2 folder"},
      {[&] {
         auto a = chain_run(fake_reproduction);
         a.push_back("--resume");
         return a;
       }(),
       fake_reproduction, "run: output folder '" + fake_reproduction + "' is a reproduction folder"},
      {[&] {
         auto a = chain_run(fig2);
         a.push_back("--resume");
         return a;
       }(),
       fig2, "run: output folder '" + fig2 + "' is a Fig. 2 folder"},
      {{"figure", "fig2", "-s", "runs=2", "-s", "samples=200", "-o", run_dir}, run_dir,
       "figure fig2: output folder '" + run_dir + "' is a run folder"},
      {{"figure", "fig2", "-s", "runs=2", "-s", "samples=200", "-o", fake_reproduction}, fake_reproduction,
       "figure fig2: output folder '" + fake_reproduction + "' is a reproduction folder"},
  };
  for (const Case& c : cases) {
    const auto before = snapshot(c.folder);
    const auto r = run_cipg(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.message << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(c.folder), before) << c.message;
  }
  // its own kind is accepted: figure fig2 rewrites a Fig. 2 folder, run --resume finishes its folder
  EXPECT_EQ(run_cipg({"figure", "fig2", "-s", "runs=2", "-s", "samples=200", "-o", fig2}).exit_code, 0);
  auto resume = chain_run(run_dir);
  resume.push_back("--resume");
  const auto r = run_cipg(resume);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("0 computed, 2 reused"), std::string::npos) << r.err;
  fs::remove_all(dir);
}

// `run` and `reproduce` take the folder lock sweeps take: while another process holds it, they
// refuse with exit 2 and write nothing.
TEST(OutputFolders, RunAndReproduceAreLockedLikeSweeps) {
  const std::string dir = make_temp_dir("folders_lock");
  const std::string run_dir = dir + "/run";
  ASSERT_EQ(run_cipg(chain_run(run_dir)).exit_code, 0);
  const std::string fresh = dir + "/fresh";
  fs::create_directories(fresh);
  {
    const FolderLock held(run_dir);
    const FolderLock held_fresh(fresh);
    const auto before = snapshot(run_dir);
    auto resume = chain_run(run_dir);
    resume.push_back("--resume");
    const std::string in_use = "is in use by another cipg process (pid " + std::to_string(getpid()) + ")";
    auto r = run_cipg(resume);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("'" + run_dir + "' " + in_use), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(run_dir), before);
    r = run_cipg(chain_run(fresh));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("'" + fresh + "' " + in_use), std::string::npos) << r.err;
    r = run_cipg({"reproduce", "--profile", "tiny", "--no-progress", "--no-videos", "-o", fresh});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_NE(r.err.find("'" + fresh + "' " + in_use), std::string::npos) << r.err;
    EXPECT_EQ(snapshot(fresh), (std::map<std::string, std::string>{{".lock", read_text(fresh + "/.lock")}}));
  }
  // a real concurrent writer: a long run holds its folder until it is stopped
  const std::string busy = dir + "/busy";
  const auto bg = testing::start_cipg({"run", "--env", "pendulum", "--algorithm", "cipg-rrc", "--runs", "1",
                                       "--iterations", "1", "-s", "samples_per_iteration=1000000000", "--no-progress",
                                       "-o", busy});
  ASSERT_TRUE(wait_for(busy + "/STATUS")) << read_text(bg.err_path);
  const auto second = run_cipg({"run", "--env", "pendulum", "--algorithm", "cipg-rrc", "--runs", "1", "--iterations",
                                "1", "-s", "samples_per_iteration=1000000000", "--no-progress", "--resume", "-o", busy});
  EXPECT_EQ(second.exit_code, 2) << second.err;
  EXPECT_NE(second.err.find("'" + busy + "' is in use by another cipg process (pid " + std::to_string(bg.pid) + ")"),
            std::string::npos)
      << second.err;
  const Stopped s = signal_and_wait(bg, SIGINT);
  EXPECT_EQ(s.exit_code, 130) << s.err;
  fs::remove_all(dir);
}

TEST(Messages, ARefusedMergeDoesNotSuggestResume) {
  const std::string dir = make_temp_dir("merge_message");
  std::ofstream(dir + "/s.toml") << "env = \"chain\"\nalgorithm = \"cipg-rrc\"\nruns = 1\niterations = 1\n"
                                    "samples_per_iteration = 50\n\n[sweep.grid]\nbeta0 = [0.1, 0.2]\n";
  ASSERT_EQ(run_cipg({"sweep", dir + "/s.toml", "--no-figures", "--no-progress", "-o", dir + "/part"}).exit_code, 0);
  fs::create_directories(dir + "/used");
  std::ofstream(dir + "/used/notes.txt") << "mine\n";
  const auto r = run_cipg({"sweep", "merge", dir + "/used", dir + "/part"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("sweep merge: output folder '" + dir + "/used' already holds results; merge into a new or empty folder"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("--resume"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir + "/used/notes.txt"), "mine\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/used"), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
