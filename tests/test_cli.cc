// End-to-end tests of the `cipg` executable's foundation commands.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "core/params.h"
#include "envs/pendulum/pendulum.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {

using testing::parse_csv;
using testing::run_cipg;

TEST(CliRollout, MountainCarCsvHasTheDocumentedColumnsAndValues) {
  const auto r = run_cipg({"rollout", "--env", "mountain_car", "--state", "-0.5,0", "--actions", "forward*3,1,0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 7u);  // header + start + 5 steps
  EXPECT_EQ(rows[0], (std::vector<std::string>{"step", "x", "v", "action", "action_name", "thrust", "reward",
                                                "terminated", "truncated"}));
  EXPECT_EQ(rows[1][0], "0");
  EXPECT_EQ(rows[1][1], "-0.5");
  EXPECT_EQ(rows[1][3], "");
  // row t = state after t steps (values of the hand-checked trajectory in test_mountain_car.cc)
  EXPECT_EQ(std::stod(rows[2][1]), -0.49917684300416926);
  EXPECT_EQ(rows[2][4], "forward");
  EXPECT_EQ(rows[2][5], "1");
  EXPECT_EQ(std::stod(rows[6][1]), -0.4918593119261084);
  EXPECT_EQ(rows[6][4], "reverse");
  EXPECT_EQ(rows[6][5], "-1");
  EXPECT_EQ(rows[6][7], "0");
}

TEST(CliRollout, PendulumWithoutNoiseFollowsTheModel) {
  const auto r = run_cipg({"rollout", "--env", "pendulum", "--state", "0.1,0", "--actions", "2*3", "--noise", "off"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = parse_csv(r.out);
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0][1], "theta");
  EXPECT_EQ(rows[0][5], "action");
  EXPECT_EQ(rows[0][7], "force");
  PendulumParams p;
  CartPoleState s{0.1, 0, 0, 0};
  for (int t = 1; t <= 3; ++t) {
    s = cartpole_integrate(p, s, 50.0, p.dt, p.substeps);
    EXPECT_EQ(std::stod(rows[t + 1][1]), s.theta) << t;
    EXPECT_EQ(std::stod(rows[t + 1][2]), s.theta_dot) << t;
    EXPECT_EQ(rows[t + 1][7], "50");
  }
}

TEST(CliRollout, StopsAtTerminationAndWritesAFile) {
  const std::string dir = testing::make_temp_dir("rollout");
  const std::string out = dir + "/traj.csv";
  const auto r = run_cipg({"rollout", "--env", "mountain_car", "--state", "0.49,0.05", "--actions", "1*10", "-o", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(parse_csv(r.out).empty());  // the trajectory goes to the file, not to stdout
  const auto rows = parse_csv(testing::read_text(out));
  // x = 0.49 + 0.05 passes the goal at 0.5 on the first step: header, step 0, step 1, then stop
  ASSERT_EQ(rows.size(), 3u);
  const auto& header = rows[0];
  const auto step = std::find(header.begin(), header.end(), "step") - header.begin();
  const auto terminated = std::find(header.begin(), header.end(), "terminated") - header.begin();
  const auto truncated = std::find(header.begin(), header.end(), "truncated") - header.begin();
  const auto columns = static_cast<std::ptrdiff_t>(header.size());
  ASSERT_TRUE(step < columns && terminated < columns && truncated < columns) << "missing columns";
  EXPECT_EQ(rows[2][step], "1");
  EXPECT_EQ(rows[2][terminated], "1");
  EXPECT_EQ(rows[2][truncated], "0");
  EXPECT_EQ(rows[1][terminated], "0");
  std::filesystem::remove_all(dir);
}

struct BadInput {
  std::string name;
  std::vector<std::string> args;
  std::string message;
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, ExitsWithCode2AndNamesTheInput) {
  const auto r = run_cipg(GetParam().args);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(GetParam().message), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

INSTANTIATE_TEST_SUITE_P(
    Foundation, CliBadInput,
    ::testing::Values(
        BadInput{"unknown_env", {"rollout", "--env", "pong", "--actions", "0"}, "unknown environment 'pong'; valid environments: chain, pendulum, mountain_car, gym_mountain_car, cartpole, acrobot"},
        BadInput{"unknown_backend", {"rollout", "--env", "chain", "--backend", "bullet", "--actions", "0"}, "no backend 'bullet'; valid backends: analytic"},
        BadInput{"unknown_param", {"rollout", "--env", "pendulum", "-p", "mass=3", "--actions", "0"}, "unknown parameter 'mass'; valid parameters: gravity"},
        BadInput{"param_out_of_range", {"rollout", "--env", "pendulum", "-p", "dt=-1", "--actions", "0"}, "'dt' = '-1' is invalid; expected a finite number in [1e-06, 10]"},
        BadInput{"state_not_number", {"rollout", "--env", "pendulum", "--state", "0.1,abc", "--actions", "0"}, "pendulum state '0.1,abc' is not a comma-separated list"},
        BadInput{"state_nan", {"rollout", "--env", "pendulum", "--state", "nan,0", "--actions", "0"}, "not a comma-separated list of finite numbers"},
        BadInput{"state_too_short", {"rollout", "--env", "pendulum", "--state", "0.1", "--actions", "0"}, "has 1 values; expected 2 to 4"},
        BadInput{"state_out_of_bounds", {"rollout", "--env", "pendulum", "--state", "2,0", "--actions", "0"}, "component 'theta' = 2 is outside"},
        BadInput{"state_not_integer", {"rollout", "--env", "chain", "--state", "3.5", "--actions", "0"}, "is not an integer"},
        BadInput{"unknown_action", {"rollout", "--env", "chain", "--actions", "up"}, "action 'up' is not valid; valid actions: 0 (left), 1 (right)"},
        BadInput{"bad_repeat", {"rollout", "--env", "chain", "--actions", "0*x"}, "repeat count must be an integer"},
        BadInput{"unwritable_output", {"rollout", "--env", "chain", "--actions", "0", "-o", "/nonexistent/dir/t.csv"}, "folder '/nonexistent/dir' does not exist"},
        BadInput{"missing_env", {"rollout", "--actions", "0"}, "--env is required"},
        BadInput{"unknown_command", {"frobnicate"}, "unknown command 'frobnicate'; valid commands: reproduce, run, sweep, compare, figure, render, rollout, envs, algorithms"}),
    [](const ::testing::TestParamInfo<BadInput>& param_info) { return param_info.param.name; });

TEST(CliEnvs, ListsEveryEnvironmentWithDefaults) {
  const auto r = run_cipg({"envs"});
  ASSERT_EQ(r.exit_code, 0);
  for (const char* needle : {"chain  [backend analytic]", "pendulum  [backend analytic]", "mountain_car  [backend analytic]",
                             "gravity = 9.8 m/s^2", "reward_timing = entered", "thrust_gain = 0.001"})
    EXPECT_NE(r.out.find(needle), std::string::npos) << needle;
}

TEST(CliHelp, EverySubcommandHasHelp) {
  for (const char* cmd : {"envs", "rollout", "render", "run", "reproduce", "figure", "sweep"}) {
    const auto r = run_cipg({cmd, "--help"});
    EXPECT_EQ(r.exit_code, 0) << cmd;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace cipg
