// Reliability v3, the environment classes: bounded work inside every documented range (the acrobot's
// angle wrap, the budget counting substeps), a non-finite state ending its episode as a failure and
// a recorded fault (never a success), every observation inside the declared box, and reset/step
// checking the caller's buffer.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "algorithms/evaluation.h"
#include "algorithms/features.h"
#include "core/error.h"
#include "envs/acrobot/acrobot.h"
#include "envs/batch_env.h"
#include "envs/registry.h"
#include "experiments/budget.h"
#include "experiments/experiment.h"
#include "tests/child_process.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {
namespace fs = std::filesystem;
using testing::make_temp_dir;
using testing::parse_csv;
using testing::read_text;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.141592653589793;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Runs `body` in a forked child for at most `seconds`; true if it returned (exit 0) in time. A hang
// (the acrobot's old wrap loop) is killed instead of hanging the test.
bool finishes_within(double seconds, const std::function<bool()>& body) {
  return testing::run_in_child(seconds, [&] { return body() ? 0 : 1; }) == 0;
}

// Runs cipg with `args` for at most `seconds` (then kills it): the exit code, or -1 when killed.
testing::CommandResult run_cipg_within(const std::vector<std::string>& args, double seconds) {
  const auto bg = testing::start_cipg(args);
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  bool killed = false;
  while (::waitpid(bg.pid, &status, WNOHANG) == 0) {
    if (Clock::now() > deadline) {
      ::kill(-bg.pid, SIGKILL);
      ::waitpid(bg.pid, &status, 0);
      killed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  testing::CommandResult r;
  r.exit_code = killed ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read_text(bg.out_path);
  r.err = read_text(bg.err_path);
  fs::remove_all(bg.dir);
  return r;
}

// Class 5: the wrap loop subtracted one period at a time: 1e300 - 2 pi == 1e300, so it never ended.
TEST(BoundedWork, TheAcrobotAngleWrapEndsForEveryAngle) {
  EXPECT_TRUE(finishes_within(10, [] {
    for (double x : {1e300, -1e300, 1e17, -3e9, 1e6, 7.0, -7.0}) {
      const double w = wrap_angle(x, -kPi, kPi);
      if (!(w >= -kPi && w <= kPi)) return false;
      // the exact remainder, where the loop's repeated subtraction can be checked
      if (std::fabs(x) < 1e7 && std::fabs(std::remainder(w - x, 2 * kPi)) > 1e-6) return false;
    }
    return !std::isfinite(wrap_angle(kInf, -kPi, kPi)) && std::isnan(wrap_angle(std::nan(""), -kPi, kPi));
  }));
  // within 16 periods it is Gymnasium's loop, bit for bit
  EXPECT_EQ(wrap_angle(20.0, -kPi, kPi), 20.0 - 2 * kPi - 2 * kPi - 2 * kPi);
}

// Class 5: acrobot dt = 10 (the top of its range) ran its single run for 46 minutes and more.
TEST(BoundedWork, AnAcrobotRunAtTheLongestStepFinishes) {
  const std::string dir = make_temp_dir("acrobot_dt10");
  const auto r = run_cipg_within({"run", "--env", "acrobot", "--algorithm", "cipg-rrc", "--runs", "1", "--iterations",
                                  "2", "-p", "dt=10", "-s", "eval_episodes=2", "-j", "1", "--no-progress", "-o",
                                  dir + "/out"},
                                 120);
  ASSERT_NE(r.exit_code, -1) << "still running after 120 s";
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(read_text(dir + "/out/STATUS"), "complete\n");
  fs::remove_all(dir);
}

// Class 5: the budget counts the work of a step (substeps, solver iterations): 1e6 Bullet substeps
// cost 1e5 times the default 10, and such a run is refused up front unless forced.
TEST(BoundedWork, TheBudgetCountsSubstepsAndRefusesUnboundedSteps) {
  const EnvironmentEntry& bullet = find_environment("pendulum", "bullet");
  EXPECT_DOUBLE_EQ(environment_step_cost(bullet, {}), bullet.sample_cost);
  EXPECT_NEAR(environment_step_cost(bullet, {{"substeps", "1000000"}}) + 1, (1 + bullet.sample_cost) * 1e5, 1e-6);
  const EnvironmentEntry& car = find_environment("mountain_car", "box2d");
  EXPECT_GT(environment_step_cost(car, {{"velocity_iterations", "1000"}, {"substeps", "100000"}}), 1e6);
  EXPECT_EQ(environment_step_cost(find_environment("chain", "analytic"), {}), 0);

  const ExperimentSpec plain = make_experiment("pendulum", "bullet", "cipg-rrc");
  const ExperimentSpec heavy = make_experiment("pendulum", "bullet", "cipg-rrc", {{"substeps", "1000000"}});
  EXPECT_GT(estimate_work({&heavy}).cpu_seconds, 1e4 * estimate_work({&plain}).cpu_seconds);

  const std::string dir = make_temp_dir("budget_substeps");
  const auto r = run_cipg_within({"run", "--env", "pendulum", "--backend", "bullet", "--algorithm", "cipg-rrc", "--runs",
                                  "1", "-p", "substeps=1000000", "--no-progress", "-o", dir + "/out"},
                                 60);
  ASSERT_NE(r.exit_code, -1) << "the run started instead of being refused";
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the estimate is"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out/config.toml")) << "a refused run wrote its folder";
  fs::remove_all(dir);
}

// The pendulum at in-range extremes whose RK4 substeps overflow to NaN within one step.
const ParamMap kOverflowingPendulum = {{"dt", "10"}, {"substeps", "2"}, {"force_magnitude", "1e6"}};

// Class 7: a NaN state failed no |theta| > limit test, so the episode ran to its step limit and
// counted as balanced.
TEST(NonFiniteState, EndsTheEpisodeAsAFailureAndAFault) {
  const auto env = make_environment("pendulum", "analytic", kOverflowingPendulum);
  std::vector<double> obs(2);
  env->reset(3, obs);
  const StepResult r = env->step(2, obs);
  EXPECT_TRUE(r.fault);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_TRUE(std::isfinite(r.reward));

  // the SIMD batch and the batch of scalar environments say the same
  for (const char* backend : {"analytic", "bullet"}) {
    ParamMap params = kOverflowingPendulum;
    if (std::string(backend) == "bullet") params["substeps"] = "10";
    const auto batch = make_batch_environment("pendulum", backend, params, 4);
    for (int lane = 0; lane < 4; ++lane) batch->reset_lane(lane, 10 + static_cast<uint64_t>(lane));
    const std::vector<int> actions(4, 2);
    bool any_fault = false;
    for (int t = 0; t < 3; ++t) {
      batch->step(4, actions);
      for (int lane = 0; lane < 4; ++lane) {
        if (batch->fault(lane)) {
          any_fault = true;
          EXPECT_TRUE(batch->terminated(lane)) << backend;
          EXPECT_FALSE(batch->truncated(lane)) << backend;
        }
        if (batch->terminated(lane)) batch->reset_lane(lane, 20 + static_cast<uint64_t>(lane));
      }
    }
    if (std::string(backend) == "analytic") {
      EXPECT_TRUE(any_fault) << backend;
    }
  }

  // an evaluation counts every faulted episode as a failure, never as balanced, on both paths
  const auto eval_env = make_environment("pendulum", "analytic", kOverflowingPendulum);
  const ExperimentSpec spec = make_experiment("pendulum", "analytic", "cipg-rrc", kOverflowingPendulum);
  const auto features = make_feature_map(spec.features, eval_env->spec());
  const GibbsPolicy policy(features->dim(), eval_env->spec().num_actions());
  for (bool batched : {true, false}) {
    EvaluationOptions options;
    options.batched = batched;
    const EpisodeStats st = evaluate_policy(*eval_env, *features, policy, 20, 7, false, options);
    EXPECT_EQ(st.success_rate, 0) << "batched " << batched;
    EXPECT_GT(st.faults, 0) << "batched " << batched;
    EXPECT_LT(st.mean_steps, 100) << "batched " << batched;
  }
}

// Class 7 on the real executable: every run of an overflowing pendulum is recorded as diverged with
// an environment fault; raw.csv says its episodes failed (it said `diverged,3000,1`), and no figure
// fails on the missing values.
TEST(NonFiniteState, ARunRecordsItAsAFaultNotAsBalanced) {
  const std::string dir = make_temp_dir("nan_run");
  const auto r = run_cipg_within({"run", "--env", "pendulum", "--algorithm", "cipg-rrc", "--runs", "2", "--iterations",
                                  "2", "-p", "dt=10", "-p", "substeps=2", "-p", "force_magnitude=1e6", "-s",
                                  "eval_episodes=5", "-j", "1", "--no-progress", "-o", dir + "/out"},
                                 120);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 diverged"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("gnuplot failed"), std::string::npos) << r.err;
  const auto raw = parse_csv(read_text(dir + "/out/raw.csv"));
  ASSERT_GE(raw.size(), 3u);
  const auto& head = raw[0];
  const auto col = [&](const std::string& name) {
    return static_cast<size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  for (size_t i = 1; i < raw.size(); ++i) {
    EXPECT_EQ(raw[i][col("status")], "diverged");
    EXPECT_EQ(raw[i][col("success_rate")], "0") << "a NaN episode counted as balanced";
  }
  const std::string runs = read_text(dir + "/out/runs.csv");
  EXPECT_NE(runs.find("environment fault in iteration 0: non-finite value"), std::string::npos) << runs;
  fs::remove_all(dir);
}

// Class 7: for every environment and backend, every real and integer parameter at each end of its
// range (one at a time): every observation of random-action episodes lies inside the declared
// observation box, or the step is a fault (13 of 188 cases left the box before). The largest
// substep and iteration counts change only the cost, and are left to BoundedWork.
TEST(ObservationBox, EveryObservationLiesInTheBoxAtEveryParameterExtreme) {
  int cases = 0;
  for (const EnvironmentEntry& e : environment_registry()) {
    for (const ParamSpec& ps : e.params()) {
      if (ps.kind != ParamSpec::Kind::kReal && ps.kind != ParamSpec::Kind::kInteger) continue;
      if (ps.name == "max_episode_steps") continue;
      for (const double v : {ps.range.min, ps.range.max}) {
        if (!std::isfinite(v)) continue;
        if (v == ps.range.max && (ps.name.find("substeps") != std::string::npos ||
                                  ps.name.find("iterations") != std::string::npos))
          continue;
        const ParamMap values = {{ps.name, format_double(v)}};
        std::unique_ptr<Environment> env;
        try {
          env = e.make(values);
        } catch (const InputError&) {
          continue;  // a combination the environment refuses up front (start_range > failure_angle)
        }
        ++cases;
        const std::string what = e.id + " (" + e.backend + ") " + ps.name + "=" + format_double(v);
        const EnvSpec& spec = env->spec();
        std::vector<double> obs(static_cast<size_t>(spec.observation.dim()));
        Rng rng(7);
        env->reset(1, obs);
        ASSERT_EQ(check_in_box(spec.observation, obs, "reset observation"), "") << what;
        const auto t0 = Clock::now();
        for (int step = 0; step < 400 && Clock::now() - t0 < std::chrono::seconds(2); ++step) {
          const int action = static_cast<int>(rng.uniform() * spec.num_actions());
          const StepResult r = env->step(action, obs);
          if (!r.fault) {
            ASSERT_EQ(check_in_box(spec.observation, obs, "observation"), "") << what << ", step " << step;
          }
          if (r.done()) env->reset(obs);
        }
      }
    }
  }
  EXPECT_GE(cases, 150);
}

// Class 13: reset and step wrote 5 doubles past a 1-element buffer.
TEST(BufferSizes, ResetAndStepRefuseABufferOfTheWrongSize) {
  for (const char* id : {"chain", "pendulum", "mountain_car", "cartpole", "acrobot"}) {
    const auto env = make_environment(id);
    const size_t dim = static_cast<size_t>(env->spec().observation.dim());
    std::vector<double> guard(dim + 8, 42.0);
    const std::span<double> small(guard.data(), 1), large(guard.data(), dim + 1);
    if (dim != 1) {
      EXPECT_THROW(env->reset(1, small), std::invalid_argument) << id;
      env->reset(1, std::span<double>(guard.data(), dim));
      EXPECT_THROW(env->step(0, small), std::invalid_argument) << id;
    }
    EXPECT_THROW(env->reset(1, large), std::invalid_argument) << id;
    for (size_t i = dim; i < guard.size(); ++i) EXPECT_EQ(guard[i], 42.0) << id << ": wrote past the buffer";
    try {
      env->step(0, large);
      ADD_FAILURE() << id << ": step accepted a buffer of " << dim + 1;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("expected " + std::to_string(dim)), std::string::npos) << e.what();
    }
  }
}

// Class 8: the grid size multiplied per-axis counts into an int: 6 axes of 64 centres gave dim 1,
// 64^5 x 2 gave -2147483647. Sizes are 64-bit products checked against kMaxFeatures.
TEST(BoundedSizes, AnRbfGridTooLargeIsRefusedWithItsSize) {
  const auto grid = [](size_t axes, size_t per_axis, bool constant) {
    std::vector<std::vector<double>> centers(axes, std::vector<double>(per_axis));
    for (auto& axis : centers)
      for (size_t k = 0; k < per_axis; ++k) axis[k] = static_cast<double>(k);
    return RbfFeatures(centers, Eigen::VectorXd::Ones(static_cast<Eigen::Index>(axes)), 0.5, constant);
  };
  for (const auto& [axes, per_axis] : std::vector<std::pair<size_t, size_t>>{{6, 64}, {5, 64}, {3, 17}}) {
    try {
      grid(axes, per_axis, true);
      ADD_FAILURE() << axes << " axes of " << per_axis << " centres were accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("at most 4096 are supported"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(grid(2, 64, false).dim(), 4096);
  EXPECT_THROW(grid(2, 64, true), InputError);  // 4097 with the constant
  // a task's layout goes through the same check: the largest chain (10000 states, one centre every
  // 2 states) is refused with the size, where 64-bit arithmetic never wraps
  const auto chain = make_environment("chain", "analytic", {{"num_states", "10000"}});
  EXPECT_THROW(make_feature_map(make_experiment("chain", "analytic", "cipg-rrc").features, chain->spec()), InputError);
}

}  // namespace
}  // namespace cipg
