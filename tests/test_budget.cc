// The budget check before work: estimates from the cost model and refusals that carry them.
#include <gtest/gtest.h>

#include "core/error.h"
#include "experiments/budget.h"
#include "experiments/runner.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {

TEST(Budget, EstimateIsTheCostModelTimesTheRuns) {
  const ExperimentSpec spec = make_experiment("pendulum", "analytic", "c-pg");
  const WorkEstimate one = estimate_work({&spec}, {1});
  EXPECT_EQ(one.runs, 1);
  EXPECT_DOUBLE_EQ(one.cpu_seconds, estimated_cost(spec) * kSecondsPerCostUnit);
  const WorkEstimate all = estimate_work({&spec});
  EXPECT_EQ(all.runs, spec.runs);
  EXPECT_DOUBLE_EQ(all.cpu_seconds, spec.runs * one.cpu_seconds);
  // memory counts every run held until the tables, whatever is still to compute
  EXPECT_DOUBLE_EQ(one.bytes, all.bytes);
  // the paper's pendulum (20 runs, 30 iterations of 3000 samples, 100 episodes) is seconds, not hours
  EXPECT_GT(all.cpu_seconds, 0.5);
  EXPECT_LT(all.cpu_seconds, 120);
}

TEST(Budget, RefusesWhatExceedsTheBoundsWithTheEstimateUnlessForced) {
  ExperimentSpec spec = make_experiment("mountain_car", "analytic", "c-pg", {}, {{"runs", "1000000"}});
  const WorkEstimate e = estimate_work({&spec});
  BudgetLimits limits;
  limits.threads = 2;
  try {
    check_budget(e, limits, false, "run");
    FAIL() << "a million runs of the car should be refused";
  } catch (const InputError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find("run: the estimate is 1000000 runs, about"), std::string::npos) << what;
    EXPECT_NE(what.find("--force"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(check_budget(e, limits, true, "run"));
  limits.max_bytes = 1;  // a memory bound is checked before the time bound
  spec.runs = 1;
  try {
    check_budget(estimate_work({&spec}), limits, false, "sweep");
    FAIL();
  } catch (const InputError& err) {
    EXPECT_NE(std::string(err.what()).find("above the memory bound of"), std::string::npos) << err.what();
  }
}

TEST(Budget, FormatsDurationsAndSizes) {
  EXPECT_EQ(format_seconds(45), "45 s");
  EXPECT_EQ(format_seconds(600), "10 min");
  EXPECT_EQ(format_seconds(3 * 3600), "3.0 h");
  EXPECT_EQ(format_seconds(10 * 86400), "10 days");
  EXPECT_EQ(format_bytes(2.5e9), "2.5 GB");
  EXPECT_EQ(format_bytes(12e6), "12 MB");
}

// On the real executable: nothing is written before the refusal; --force starts (and says the estimate).
TEST(Budget, TheExecutableRefusesBeforeWritingAndForceOverrides) {
  const std::string dir = testing::make_temp_dir("budget");
  const auto r = testing::run_cipg({"run", "--env", "mountain_car", "--algorithm", "c-pg", "--runs", "1000000", "-o",
                                    dir + "/o"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("run: the estimate is 1000000 runs"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/o"));
  const auto e = testing::run_cipg({"run", "--env", "chain", "--algorithm", "c-pg", "-s", "eval_episodes=10000000",
                                    "-s", "eval_max_steps=100000000", "-o", dir + "/e"});
  EXPECT_EQ(e.exit_code, 0) << e.err;  // the chain has no episodes to evaluate: nothing to refuse
  const auto sweep = testing::run_cipg({"reproduce", "--profile", "tiny", "--no-videos", "--no-progress", "--force",
                                        "-o", dir + "/f"});
  EXPECT_EQ(sweep.exit_code, 0) << sweep.err;
  EXPECT_NE(sweep.err.find("reproduce: the estimate is 229 runs"), std::string::npos) << sweep.err;
  EXPECT_NE(sweep.err.find("(--force: no bound applies)"), std::string::npos) << sweep.err;
  const auto car = testing::run_cipg({"run", "--env", "mountain_car", "--algorithm", "c-pg", "-s",
                                      "eval_episodes=10000000", "-o", dir + "/c"});
  EXPECT_EQ(car.exit_code, 2) << car.err;
  EXPECT_NE(car.err.find("above the bound of"), std::string::npos) << car.err;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cipg
