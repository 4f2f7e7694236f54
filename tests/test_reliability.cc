// Reliability: interrupted and resumed work, bad input on every command, pinned results.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::read_text;
using testing::run_cipg;


int count_records(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "runs", ec)) n += e.path().extension() == ".json" ? 1 : 0;
  return n;
}

// SIGINT and SIGTERM mid-run: finished runs are kept, STATUS names the missing ones, the exit code
// is 130, no temporary file is left, and --resume completes with results identical to an
// uninterrupted run.
TEST(Interrupt, StopsCleanlyAndResumesToIdenticalResults) {
  const std::string dir = make_temp_dir("interrupt");
  auto args = [&](const std::string& out) {
    // about 0.1 s per run: after the second record the other ten need ~0.5 s, far longer than
    // the 5 ms poll, so the signal lands mid-way even on a loaded machine
    return std::vector<std::string>{"run", "--env", "pendulum", "--algorithm", "cipg-rrc", "--runs", "12", "--iterations",
                                    "15", "-s", "eval_episodes=5", "-j", "2", "--no-progress", "-o", out};
  };
  ASSERT_EQ(run_cipg(args(dir + "/reference")).exit_code, 0);
  const std::string reference = read_text(dir + "/reference/raw.csv");
  for (int sig : {SIGINT, SIGTERM}) {
    const std::string out = dir + "/interrupted" + std::to_string(sig);
    const auto bg = testing::start_cipg(args(out));
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (count_records(out) < 2 && std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_EQ(kill(bg.pid, sig), 0);
    const auto r = testing::wait_cipg(bg);
    const int kept = count_records(out);
    ASSERT_LT(kept, 12) << "the run finished before signal " << sig << " arrived; make it longer";
    EXPECT_EQ(r.exit_code, 130) << r.err;
    EXPECT_NE(r.err.find("interrupted"), std::string::npos);
    EXPECT_GE(kept, 2);
    const std::string status = read_text(out + "/STATUS");
    EXPECT_NE(status.find("incomplete: " + std::to_string(12 - kept) + " of 12 runs missing"), std::string::npos)
        << status;
    EXPECT_FALSE(fs::exists(out + "/raw.csv"));  // aggregates wait for every run
    for (const auto& e : fs::recursive_directory_iterator(out))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    auto again = args(out);
    again.push_back("--resume");
    const auto resumed = run_cipg(again);
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.err.find(std::to_string(12 - kept) + " computed, " + std::to_string(kept) + " reused"),
              std::string::npos)
        << resumed.err;
    EXPECT_EQ(read_text(out + "/raw.csv"), reference);
    EXPECT_EQ(read_text(out + "/STATUS"), "complete\n");
  }
  fs::remove_all(dir);
}

uint64_t fnv1a(const std::string& text, uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

// A short reproduction's raw results, pinned. Bit-identical results hold for the same binary and
// instruction set (docs/determinism.md): the pin is checked for x86-64-v3 builds (the release preset
// on an AVX2/FMA machine); other builds only check that the runs at 1, 2 and 4 threads agree.
// Issue 18 moved it from 571ebc2e0cc4421 (per-episode evaluation streams and the batched SIMD
// evaluation; docs/determinism.md); issue 24 from c3ddf126f76145b by adding the mean_return column
// to raw.csv (the same files with that column removed hash to c3ddf126f76145b again).
TEST(Determinism, PinnedHashOfATinyReproduction) {
  const std::string dir = make_temp_dir("pinned");
  const char* threads[3] = {"1", "2", "4"};
  std::string hashes[3];
  uint64_t added_hashes[3] = {};
  for (int attempt = 0; attempt < 3; ++attempt) {
    const std::string out = dir + "/r" + std::to_string(attempt);
    const auto r = run_cipg(
        {"reproduce", "--profile", "tiny", "--no-progress", "--no-videos", "-j", threads[attempt], "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // pinned: the files the pin was taken on; added: the sensitivity rows and the restart-clock reading
    // (issue 27), whose results only have to agree across thread counts
    std::vector<fs::path> files, added;
    for (const auto& e : fs::recursive_directory_iterator(out))
      if (e.path().filename() == "raw.csv" || e.path().filename() == "norms.csv") {
        const std::string rel = fs::relative(e.path(), out).string();
        const bool is_added = rel.rfind("sensitivity/", 0) == 0 || rel.rfind("readings/restart-clock-greedy/", 0) == 0;
        (is_added ? added : files).push_back(e.path());
      }
    std::sort(files.begin(), files.end());
    std::sort(added.begin(), added.end());
    EXPECT_EQ(files.size(), 66u);  // 12 main experiments x 4 readings + 17 ablation experiments + Fig. 2
    EXPECT_EQ(added.size(), 58u);  // 12 of the restart-clock reading + 46 sensitivity experiments
    uint64_t h = 1469598103934665603ULL, h_added = h;
    for (const auto& f : files) h = fnv1a(fs::relative(f, out).string() + "\n" + read_text(f), h);
    for (const auto& f : added) h_added = fnv1a(fs::relative(f, out).string() + "\n" + read_text(f), h_added);
    std::ostringstream hex;
    hex << std::hex << h;
    hashes[attempt] = hex.str();
    added_hashes[attempt] = h_added;
  }
  EXPECT_EQ(added_hashes[0], added_hashes[1]) << "1 and 2 threads disagree on the added experiments";
  EXPECT_EQ(added_hashes[0], added_hashes[2]) << "1 and 4 threads disagree on the added experiments";
  EXPECT_EQ(hashes[0], hashes[1]) << "1 and 2 threads disagree";
  EXPECT_EQ(hashes[0], hashes[2]) << "1 and 4 threads disagree";
#if defined(CIPG_ISA_X86_64_V3)
  EXPECT_EQ(hashes[0], "a60b6db44063451b") << "the tiny reproduction's raw results changed; if intended, update the pin";
#endif
  fs::remove_all(dir);
}

struct BadInput {
  std::string name;
  std::vector<std::string> args;
  std::string message;
};
void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }
class BadInputs : public ::testing::TestWithParam<BadInput> {};

// Every class of bad input: one message naming the input, the value and what is valid; exit code
// 2; nothing written.
TEST_P(BadInputs, ExitWithCode2AndAClearMessage) {
  const std::string dir = make_temp_dir("bad_input");
  std::vector<std::string> args;
  for (auto a : GetParam().args) {
    const auto at = a.find("@DIR");
    if (at != std::string::npos) a.replace(at, 4, dir);
    args.push_back(a);
  }
  {
    std::ofstream(dir + "/bad.toml") << "env = \"chain\"\nalgorithm = \"cipg-rrc\"\nxi = 3\n";
    std::ofstream(dir + "/policy.json") << "{\"format\": \"cipg-policy-1\", \"config\": 3}";
    std::ofstream(dir + "/notjson.json") << "{ not json";
    std::ofstream(dir + "/file") << "x";
  }
  const auto before = std::distance(fs::directory_iterator(dir), fs::directory_iterator());
  std::string message = GetParam().message;
  if (const auto at = message.find("@DIR"); at != std::string::npos) message.replace(at, 4, dir);
  const auto r = run_cipg(args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), before);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Commands, BadInputs,
    ::testing::Values(
        BadInput{"run_unknown_env", {"run", "--env", "pong", "--algorithm", "c-pg", "-o", "@DIR/o"}, "unknown environment 'pong'"},
        BadInput{"run_unknown_algorithm", {"run", "--env", "chain", "--algorithm", "ppo", "-o", "@DIR/o"}, "unknown algorithm 'ppo'; valid algorithms: c-pg, rlstd-pg, cipg-rrc, cipg-frrc"},
        BadInput{"run_unknown_backend", {"run", "--env", "pendulum", "--backend", "mujoco", "--algorithm", "c-pg", "-o", "@DIR/o"}, "has no backend 'mujoco'"},
        BadInput{"run_unknown_param", {"run", "--env", "chain", "--algorithm", "c-pg", "-s", "lr=1", "-o", "@DIR/o"}, "unknown parameter 'lr'; valid parameters: runs"},
        BadInput{"run_bad_value", {"run", "--env", "chain", "--algorithm", "c-pg", "-s", "gamma=2", "-o", "@DIR/o"}, "'gamma' = '2' is invalid; expected a finite number in [0, 1]"},
        BadInput{"run_nan", {"run", "--env", "chain", "--algorithm", "c-pg", "-s", "beta0=nan", "-o", "@DIR/o"}, "'beta0' = 'nan' is invalid"},
        BadInput{"run_inf", {"run", "--env", "chain", "--algorithm", "c-pg", "-p", "end_reward=inf", "-o", "@DIR/o"}, "'end_reward' = 'inf' is invalid"},
        BadInput{"run_malformed_assignment", {"run", "--env", "chain", "--algorithm", "c-pg", "-s", "gamma", "-o", "@DIR/o"}, "--set 'gamma' is not of the form key=value"},
        BadInput{"run_missing_config", {"run", "--config", "@DIR/none.toml", "-o", "@DIR/o"}, "config file '@DIR/none.toml' cannot be read"},
        BadInput{"run_bad_config_key", {"run", "--config", "@DIR/bad.toml", "-o", "@DIR/o"}, "unknown key 'xi'"},
        BadInput{"run_unwritable_out", {"run", "--env", "chain", "--algorithm", "c-pg", "-o", "@DIR/file/o"}, "cannot be created"},
        BadInput{"run_out_is_file", {"run", "--env", "chain", "--algorithm", "c-pg", "-o", "@DIR/file"}, "exists and is not a folder"},
        BadInput{"run_runs_type", {"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "many", "-o", "@DIR/o"}, "--runs"},
        BadInput{"reproduce_profile", {"reproduce", "--profile", "huge", "-o", "@DIR/o"}, "unknown profile 'huge'; valid profiles: paper, quick, tiny"},
        BadInput{"reproduce_backend", {"reproduce", "--profile", "tiny", "--backend", "gpu", "-o", "@DIR/o"}, "unknown backend 'gpu'; valid backends: analytic, physics"},
        BadInput{"reproduce_resume_without_out", {"reproduce", "--resume"}, "--resume needs the --out folder"},
        BadInput{"figure_unknown", {"figure", "fig5", "-o", "@DIR/o"}, "unknown figure 'fig5'; valid figures: fig2"},
        BadInput{"figure_bad_param", {"figure", "fig2", "-s", "samples=0", "-o", "@DIR/o"}, "'samples' = '0' is invalid"},
        BadInput{"figure_record_every_above_samples", {"figure", "fig2", "-s", "samples=10", "-s", "record_every=100", "-o", "@DIR/o"}, "record_every (100) must not exceed samples (10)"},
        BadInput{"figure_chain_too_long_for_its_features", {"figure", "fig2", "-p", "num_states=200", "-o", "@DIR/o"}, "num_states <= 127"},
        BadInput{"figure_negative_threads", {"figure", "fig2", "-j", "-2", "-o", "@DIR/o"}, "--threads: Value -2 not in range 0 to 4096"},
        BadInput{"run_negative_runs", {"run", "--env", "chain", "--algorithm", "c-pg", "--runs", "-1", "-o", "@DIR/o"}, "--runs: Value -1 not in range 1 to 1000000"},
        BadInput{"run_negative_iterations", {"run", "--env", "chain", "--algorithm", "c-pg", "--iterations", "-3", "-o", "@DIR/o"}, "--iterations: Value -3 not in range 0 to 1000000"},
        BadInput{"run_negative_seed", {"run", "--env", "chain", "--algorithm", "c-pg", "--seed", "-5", "-o", "@DIR/o"}, "'seed' = '-5' is invalid"},
        BadInput{"run_negative_threads", {"run", "--env", "chain", "--algorithm", "c-pg", "-j", "-1", "-o", "@DIR/o"}, "--threads: Value -1 not in range 0 to 4096"},
        BadInput{"run_chain_too_long_for_its_features", {"run", "--env", "chain", "--algorithm", "c-pg", "-p", "num_states=200", "-o", "@DIR/o"}, "101 RBF centres (every 2 from 1 to 201); at most 64 are supported, i.e. num_states <= 127"},
        BadInput{"run_eval_max_steps", {"run", "--env", "mountain_car", "--algorithm", "c-pg", "-s", "eval_max_steps=200000000", "-o", "@DIR/o"}, "'eval_max_steps' = '200000000' is invalid"},
        BadInput{"run_gamma_one_on_the_chain", {"run", "--env", "chain", "--algorithm", "c-pg", "-s", "gamma=1", "-o", "@DIR/o"}, "gamma = 1 is invalid on the chain"},
        BadInput{"run_zero_min_denominator", {"run", "--env", "chain", "--algorithm", "cipg-rrc", "-s", "critic_min_denominator=0", "-o", "@DIR/o"}, "'critic_min_denominator' = '0' is invalid"},
        BadInput{"run_pendulum_start_outside_failure", {"run", "--env", "pendulum", "--algorithm", "c-pg", "-p", "failure_angle=0.1", "-o", "@DIR/o"}, "start_range (0.2) must not exceed failure_angle (0.1)"},
        BadInput{"run_pendulum_failure_angle_out_of_range", {"run", "--env", "pendulum", "--algorithm", "c-pg", "-p", "failure_angle=4", "-o", "@DIR/o"}, "'failure_angle' = '4' is invalid"},
        BadInput{"rollout_negative_max_steps", {"rollout", "--env", "chain", "--actions", "0", "--max-steps", "-4"}, "--max-steps: Value -4 not in range 1 to 100000000"},
        BadInput{"rollout_bullet_param_names_backend", {"rollout", "--env", "pendulum", "--backend", "bullet", "-p", "substeps=0", "--actions", "1"}, "pendulum (bullet)"},
        BadInput{"rollout_missing_policy", {"rollout", "--env", "chain", "--policy", "@DIR/none.json"}, "policy file '@DIR/none.json' cannot be read"},
        BadInput{"rollout_policy_not_json", {"rollout", "--env", "chain", "--policy", "@DIR/notjson.json"}, "is malformed"},
        BadInput{"rollout_policy_wrong_fields", {"rollout", "--env", "chain", "--policy", "@DIR/policy.json"}, "is malformed"},
        BadInput{"rollout_state_inf", {"rollout", "--env", "mountain_car", "--state", "inf,0", "--actions", "1"}, "not a comma-separated list of finite numbers"},
        BadInput{"rollout_action_out_of_range", {"rollout", "--env", "mountain_car", "--actions", "3"}, "action '3' is not valid; valid actions: 0 (reverse), 1 (coast), 2 (forward)"}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace cipg

namespace cipg {
namespace {

// A forced numerical fault is recorded per run (runs.csv: status, iteration, source, reason; the
// per-run record), the run stops there, and the aggregate excludes it and says so.
TEST(Faults, DivergedRunsAreRecordedAndExcluded) {
  const std::string dir = testing::make_temp_dir("faults");
  const auto r = run_cipg({"run", "--env", "chain", "--algorithm", "cipg-rrc", "--runs", "3", "--iterations", "3", "-s",
                           "critic_min_denominator=1", "--no-progress", "-o", dir + "/out"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("3 diverged"), std::string::npos) << r.err;
  const auto runs = testing::parse_csv(testing::read_text(dir + "/out/runs.csv"));
  ASSERT_EQ(runs.size(), 4u);
  for (size_t i = 1; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i][2], "diverged");
    EXPECT_EQ(runs[i][4], "1");         // fault iteration
    EXPECT_EQ(runs[i][5], "critic");    // fault source
    EXPECT_NE(runs[i][6].find("near-zero Sherman-Morrison denominator"), std::string::npos) << runs[i][6];
  }
  const auto summary = testing::parse_csv(testing::read_text(dir + "/out/summary.csv"));
  ASSERT_GE(summary.size(), 2u);
  EXPECT_EQ(summary[0][2], "runs_used");
  EXPECT_EQ(summary[1][2], "0");
  EXPECT_EQ(summary[1][3], "3");  // runs_excluded
  // the policy kept for a diverged run is the one after its last completed iteration (here the
  // initial one), and it drives a rollout
  const std::string policy = dir + "/out/policies/run_000.json";
  EXPECT_NE(read_text(policy).find("\"iterations\": 0"), std::string::npos) << read_text(policy);
  const auto rollout = run_cipg({"rollout", "--env", "chain", "--policy", policy, "--max-steps", "5"});
  EXPECT_EQ(rollout.exit_code, 0) << rollout.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
