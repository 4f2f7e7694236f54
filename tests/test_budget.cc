// The budget check before work: estimates from the cost model and refusals that carry them.
#include <gtest/gtest.h>

#include "core/error.h"
#include "experiments/budget.h"
#include "experiments/runner.h"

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

}  // namespace
}  // namespace cipg
