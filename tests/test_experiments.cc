// Experiments end to end: configuration files, output folders, determinism, resume, Fig. 2,
// the tiny reproduction and policy files, through the library and the real executable.
#include <gtest/gtest.h>

#include <array>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "algorithms/actor_critic.h"
#include "core/error.h"
#include "core/version.h"
#include "paper/fig2.h"
#include "experiments/results_io.h"
#include "experiments/stats.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::read_text;
using testing::run_cipg;

// At k = 1999 samples RRC (xi 1e-4) has the total ridge xi (k + 1) = 0.2 of RC (xi 0.2): the two
// batch systems are the same matrix, so in every run their norms meet there; the mean curves
// therefore cross within one recording interval of k = 1999.
TEST(Fig2, RcAndRrcCrossWhereTheirRidgesAreEqual) {
  Fig2Params p;
  p.runs = 3;
  p.samples = 2600;
  p.record_every = 1;
  const Fig2Result r = run_fig2(p, {}, 2);
  const NormCurve& rc = r.curve("rc");
  const NormCurve& rrc = r.curve("rrc");
  EXPECT_NEAR(rc.theta_norm[1998].mean, rrc.theta_norm[1998].mean, 1e-9 * rc.theta_norm[1998].mean);  // k = 1999
  bool frrc_crosses = false, literal_crosses = false;
  for (const auto& c : r.crossings) {
    if (c.a == "rc" && c.b == "rrc") {
      EXPECT_GT(c.sample, 1990);
      EXPECT_LT(c.sample, 2010);
    }
    // FRRC's default weight 2n xi gives it RRC's ridge every 2n samples, so it meets RC near 2000
    // too; with the literal weight xi its ridge is 2n = 24 times weaker and it never does.
    if (c.a == "rc" && c.b == "frrc") {
      frrc_crosses = c.sample >= 0;
      EXPECT_GT(c.sample, 1900);
      EXPECT_LT(c.sample, 2100);
    }
    literal_crosses = literal_crosses || (c.a == "rc" && c.b == "frrc-literal" && c.sample >= 0);
  }
  EXPECT_TRUE(frrc_crosses);
  EXPECT_FALSE(literal_crosses);
  EXPECT_EQ(r.curve("frrc-literal").diverged_runs, 0);
}

TEST(Config, ResolvedConfigurationReadsBackToTheSameExperiment) {
  const ExperimentSpec spec =
      make_experiment("pendulum", "analytic", "cipg-frrc", {{"noise_amplitude", "5"}}, {{"runs", "3"}, {"critic_xi", "0.001"}});
  const std::string text = experiment_config_toml(spec);
  const ExperimentSpec back = parse_experiment_config(text, "test");
  EXPECT_EQ(experiment_config_toml(back), text);
  EXPECT_EQ(back.runs, 3);
  EXPECT_EQ(back.algorithm_params.as<ActorCriticParams>().critic.xi, 0.001);
  EXPECT_EQ(back.protocol.samples_per_iteration, 3000);
  EXPECT_EQ(back.iterations, 30);
  EXPECT_NE(text.find("noise_amplitude = 5"), std::string::npos);
}

struct BadConfig {
  std::string name, text, message;
};
void PrintTo(const BadConfig& b, std::ostream* os) { *os << b.name; }
class ConfigErrors : public ::testing::TestWithParam<BadConfig> {};

TEST_P(ConfigErrors, NameTheKeyAndWhatIsValid) {
  try {
    parse_experiment_config(GetParam().text, "bad.toml");
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(GetParam().message), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Experiments, ConfigErrors,
    ::testing::Values(
        BadConfig{"unknown_key", "env = \"chain\"\nalgorithm = \"c-pg\"\nepochs = 3\n", "unknown key 'epochs'; valid keys"},
        BadConfig{"wrong_type", "env = \"chain\"\nalgorithm = \"c-pg\"\nruns = \"five\"\n", "key 'runs' has a string value"},
        BadConfig{"float_for_int", "env = \"chain\"\nalgorithm = \"c-pg\"\nruns = 2.5\n", "'runs' = '2.5' is invalid"},
        BadConfig{"out_of_range", "env = \"chain\"\nalgorithm = \"c-pg\"\ngamma = 1.5\n", "'gamma' = '1.5' is invalid; expected a finite number in [0, 1]"},
        BadConfig{"nan", "env = \"chain\"\nalgorithm = \"c-pg\"\nbeta0 = nan\n", "key 'beta0' is not finite"},
        BadConfig{"unknown_env", "env = \"pong\"\nalgorithm = \"c-pg\"\n", "unknown environment 'pong'"},
        BadConfig{"unknown_algorithm", "env = \"chain\"\nalgorithm = \"ppo\"\n", "unknown algorithm 'ppo'"},
        BadConfig{"unknown_env_param", "env = \"chain\"\nalgorithm = \"c-pg\"\n[env_params]\nslip = 0.2\n", "unknown key 'env_params.slip'"},
        BadConfig{"bool_type", "env = \"chain\"\nalgorithm = \"c-pg\"\neval_greedy = 1\n", "key 'eval_greedy' has a number value; expected true or false"},
        BadConfig{"choice_type", "env = \"chain\"\nalgorithm = \"c-pg\"\npsi_policy = 2\n", "key 'psi_policy' has a number value; expected one of: current, behaviour"},
        BadConfig{"syntax", "env = \"chain\nalgorithm", "not valid TOML"},
        BadConfig{"missing_env", "algorithm = \"c-pg\"\n", "key 'env' is required"}),
    [](const ::testing::TestParamInfo<BadConfig>& param_info) { return param_info.param.name; });

TEST(Config, EveryShippedConfigurationParses) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(CIPG_SOURCE_DIR) / "configs")) {
    if (entry.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_experiment_config(entry.path())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 3);
}

// Same seed, same raw results, bit for bit, for 1, 2 and 4 worker threads.
TEST(Determinism, RawResultsAreIdenticalForOneTwoAndFourThreads) {
  const std::string dir = make_temp_dir("determinism");
  for (const char* env : {"chain", "pendulum"}) {
    std::string raw[3];
    for (int t : {1, 2, 4}) {
      const std::string out = dir + "/" + env + std::to_string(t);
      const auto r = run_cipg({"run", "--env", env, "--algorithm", "cipg-frrc", "--runs", "4", "--iterations", "3", "-s",
                               "samples_per_iteration=300", "-s", "eval_episodes=3", "-j", std::to_string(t), "-o", out});
      ASSERT_EQ(r.exit_code, 0) << r.err;
      raw[t / 2] = read_text(out + "/raw.csv");
      EXPECT_EQ(read_text(out + "/STATUS"), "complete\n");
    }
    EXPECT_FALSE(raw[0].empty());
    EXPECT_EQ(raw[0], raw[1]) << env << ": 1 and 2 threads";
    EXPECT_EQ(raw[0], raw[2]) << env << ": 1 and 4 threads";
  }
  fs::remove_all(dir);
}

// Removing finished runs and resuming recomputes exactly them, with identical results.
TEST(Resume, RecomputesOnlyMissingRunsWithIdenticalResults) {
  const std::string dir = make_temp_dir("resume");
  const std::vector<std::string> args = {"run", "--env", "mountain_car", "--algorithm", "c-pg", "--runs", "4",
                                         "--iterations", "2", "-s", "samples_per_iteration=200", "-s", "eval_episodes=2",
                                         "-o", dir + "/out"};
  ASSERT_EQ(run_cipg(args).exit_code, 0);
  const std::string raw = read_text(dir + "/out/raw.csv");
  fs::remove(dir + "/out/runs/run_001.json");
  fs::remove(dir + "/out/runs/run_003.json");
  fs::remove(dir + "/out/raw.csv");
  std::vector<std::string> again = args;
  const auto refused = run_cipg(again);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("already holds results; pass --resume"), std::string::npos);
  again.push_back("--resume");
  const auto r = run_cipg(again);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 computed, 2 reused"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir + "/out/raw.csv"), raw);
  // a different configuration may not resume into the folder
  again[8] = "3";  // --iterations 3
  const auto mismatch = run_cipg(again);
  EXPECT_EQ(mismatch.exit_code, 2);
  EXPECT_NE(mismatch.err.find("config.toml differs"), std::string::npos) << mismatch.err;
  fs::remove_all(dir);
}

TEST(Run, ConfigFileAndPolicyFileRoundTrip) {
  const std::string dir = make_temp_dir("run_config");
  {
    std::ofstream cfg(dir + "/c.toml");
    cfg << "env = \"chain\"\nalgorithm = \"cipg-rrc\"\nruns = 2\niterations = 2\n[env_params]\nreward_timing = \"left\"\n";
  }
  auto r = run_cipg({"run", "--config", dir + "/c.toml", "-o", dir + "/a"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // the resolved configuration reproduces the run
  r = run_cipg({"run", "--config", dir + "/a/config.toml", "-o", dir + "/b"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(dir + "/a/raw.csv"), read_text(dir + "/b/raw.csv"));
  EXPECT_NE(read_text(dir + "/a/config.toml").find("reward_timing = \"left\""), std::string::npos);
  for (const char* f : {"raw.csv", "runs.csv", "summary.csv", "figures/mse_vstar.png", "figures/mse_vstar.svg",
                        "policies/run_000.json", "runs/run_001.json"})
    EXPECT_TRUE(fs::exists(fs::path(dir) / "a" / f)) << f;
  // every run record names the code that computed it
  const std::string record = read_text(dir + "/a/runs/run_001.json");
  EXPECT_NE(record.find(std::string("\"cipg_version\": \"") + version() + "\""), std::string::npos) << record.substr(0, 300);
  EXPECT_NE(record.find(std::string("\"git_commit\": \"") + git_commit() + "\""), std::string::npos);
  // the policy drives a rollout
  r = run_cipg({"rollout", "--env", "chain", "--policy", dir + "/a/policies/run_000.json", "--state", "3", "--max-steps", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(testing::parse_csv(r.out).size(), 7u);
  const PolicyFile pf = read_policy_file(dir + "/a/policies/run_000.json");
  EXPECT_EQ(pf.policy.kind, "gibbs");
  ASSERT_NE(pf.policy.array("u"), nullptr);
  EXPECT_EQ(pf.policy.array("u")->rows(), 12);
  EXPECT_EQ(pf.policy.array("u")->cols(), 2);
  EXPECT_EQ(pf.iterations, 2);
  // a policy cannot drive another environment
  r = run_cipg({"rollout", "--env", "pendulum", "--policy", dir + "/a/policies/run_000.json", "--max-steps", "5"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("learned on 'chain'"), std::string::npos);
  fs::remove_all(dir);
}

// The tiny profile runs every stage of the reproduction and writes every artefact.
TEST(Reproduce, TinyProfileWritesEveryArtefact) {
  const std::string dir = make_temp_dir("reproduce");
  const auto r = run_cipg({"reproduce", "--profile", "tiny", "-o", dir + "/out", "--no-progress"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path out = fs::path(dir) / "out";
  for (const char* f : {"REPORT.md", "STATUS", "reproduce.toml", "table1.csv", "fig2/norms.csv", "fig2/crossings.csv",
                        "fig2/fig2.png", "fig2/fig2.svg", "figures/fig3.png", "figures/fig3.svg", "figures/fig4-cipg-rrc.png",
                        "figures/fig6.png", "figures/fig7.svg", "figures/fig9.png", "figures/fig10.png",
                        "chain-analytic-cipg-rrc/raw.csv", "pendulum-analytic-c-pg/summary.csv",
                        "mountain_car-analytic-rlstd-pg/policies/run_001.json",
                        "ablations/chain-reward-left/chain-analytic-cipg-frrc/raw.csv",
                        "sensitivity/chain-sigma3/chain-analytic-cipg-frrc/raw.csv",
                        "sensitivity/car-xi1e-6/mountain_car-analytic-cipg-frrc/raw.csv", "numbers.md",
                        "readings/iteration-clock/pendulum-analytic-cipg-rrc/raw.csv",
                        "readings/iteration-clock-greedy/mountain_car-analytic-c-pg/summary.csv",
                        "videos/chain-analytic-cipg-rrc.mp4",
                        "videos/pendulum-analytic-cipg-rrc.mp4", "videos/mountain_car-analytic-cipg-rrc.mp4"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string report = read_text(out / "REPORT.md");
  for (const char* needle :
       {"## Verdicts", "| figure | paper's claim | paper | region (decides) | as-written | iteration-clock | greedy | "
                       "iteration-clock-greedy | restart-clock-greedy | reproduced under |",
        "### Uncertainty of the counts", "### Checks (reading-independent)", "### Diagnostics (never counted)",
        "### Greedy or stochastic evaluation", ", commit ", "Fig. 2", "Fig. 3", "Fig. 4", "Fig. 6", "Fig. 7",
        "Figs. 9-10", "## Table I", "## OPEN choices used", "## Sensitivity to the OPEN settings", "## Ablations",
        "## Diverged runs", "Videos of final policies"})
    EXPECT_NE(report.find(needle), std::string::npos) << needle;
  // The learning-curve table's bottom row counts its cells: per reading, "R / I / N of C" with C the
  // claims that have a verdict (not comparable ones stay out of the denominator).
  std::istringstream lines(report);
  std::string line;
  const size_t readings = 5;
  std::vector<std::array<int, 4>> counted(readings, {0, 0, 0, 0});  // reproduced, inconclusive, not, not comparable
  std::vector<std::string> stated;
  auto cells = [](const std::string& row) {  // a markdown row's cells, trimmed
    std::vector<std::string> trimmed;
    for (size_t start = 1, bar; (bar = row.find('|', start)) != std::string::npos; start = bar + 1) {
      const size_t first = row.find_first_not_of(' ', start);
      const size_t last = row.find_last_not_of(' ', bar - 1);
      trimmed.push_back(first < bar && last >= first ? row.substr(first, last - first + 1) : "");
    }
    return trimmed;
  };
  bool in_table = false;  // between the learning-curve table's header and its bottom row
  while (std::getline(lines, line)) {
    if (line.find("| region (decides) | as-written |") != std::string::npos) in_table = true;
    if (in_table && (line.rfind("| Fig", 0) == 0)) {
      const auto c = cells(line);
      ASSERT_GE(c.size(), 4 + readings) << line;
      for (size_t k = 0; k < readings; ++k) {
        const std::string& v = c[4 + k];
        const int which = v == "reproduced" ? 0 : v == "inconclusive" ? 1 : v == "not reproduced" ? 2 : 3;
        counted[k][static_cast<size_t>(which)]++;
      }
    }
    if (in_table && line.rfind("| **reproduced / inconclusive / not reproduced**", 0) == 0) {
      const auto c = cells(line);
      ASSERT_GE(c.size(), 4 + readings) << line;
      for (size_t k = 0; k < readings; ++k) stated.push_back(c[4 + k]);
      in_table = false;
    }
  }
  ASSERT_EQ(stated.size(), readings) << "no counts row";
  for (size_t k = 0; k < readings; ++k) {
    const auto& n = counted[k];
    std::string expected = "**" + std::to_string(n[0]) + " / " + std::to_string(n[1]) + " / " + std::to_string(n[2]) +
                           " of " + std::to_string(n[0] + n[1] + n[2]);
    if (n[3] > 0) expected += " (" + std::to_string(n[3]) + " not comparable)";
    EXPECT_EQ(stated[k], expected + "**") << "reading " << k;
  }
  EXPECT_EQ(read_text(out / "STATUS"), "complete\n");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace cipg
