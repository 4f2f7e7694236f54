// The suite as a user extends it: a toy environment, its task entry and a toy algorithm are
// registered from this file, outside the library, and run through cipg's own runner, evaluation,
// records and tables. Nothing in envs/, algorithms/, tasks/ or experiments/ names them.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "algorithms/algorithm.h"
#include "algorithms/gibbs_kind.h"
#include "envs/registry.h"
#include "experiments/jobs.h"
#include "tasks/task.h"
#include "tests/cli_harness.h"

namespace {

using namespace cipg;

// A corridor of integer cells 0..length: action 1 moves right, action 0 left (clamped at 0);
// reaching `length` ends the episode with reward 1, every other step costs 0.
struct CorridorParams {
  int length = 5;
  int max_episode_steps = 50;
  void bind(ParamList& p) {
    p.integer("length", length, "cells", "cells to the goal", {1, 100});
    p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit", {1, 1000});
  }
};

class Corridor final : public Environment {
 public:
  explicit Corridor(const CorridorParams& p) : p_(p) {
    spec_.id = "corridor";
    spec_.backend = "analytic";
    spec_.state = {{"cell"}, {""}, {0}, {static_cast<double>(p.length)}};
    spec_.observation = spec_.state;
    spec_.action_names = {"left", "right"};
    spec_.input_name = "move";
    spec_.max_episode_steps = p.max_episode_steps;
    spec_.goal = EnvSpec::Goal::kReach;
  }
  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> s) const override { s[0] = cell_; }
  void observe(std::span<double> o) const override { o[0] = cell_; }
  void sample_state(Rng& rng, std::span<double> s) const override {
    s[0] = static_cast<double>(rng.uniform_int(p_.length));
  }
  void describe(Scene&) const override {}

 protected:
  void sample_start_state(Rng&, std::span<double> s) const override { s[0] = 0; }
  void write_state(std::span<const double> s) override { cell_ = static_cast<int>(s[0]); }
  StepResult advance(int action) override {
    cell_ = std::max(0, cell_ + (action == 1 ? 1 : -1));
    StepResult r;
    r.terminated = cell_ >= p_.length;
    r.reward = r.terminated ? 1.0 : 0.0;
    return r;
  }

 private:
  CorridorParams p_;
  EnvSpec spec_;
  int cell_ = 0;
};

// The toy learner's own parameter (beside the protocol's m and gamma).
struct ChaserParams {
  double step = 0.1;
  void bind(ParamList& p) { p.real("chaser_step", step, "", "logit step per unit of reward", {0, 10}); }
};

// A one-line REINFORCE-flavoured learner without a critic: after every sampled transition it
// raises the logit of the action taken by `step` times the reward (the policy gradient of a bandit).
class RewardChaser final : public Algorithm {
 public:
  RewardChaser(const AlgorithmSetup& setup, const ChaserParams& p)
      : protocol_(setup.protocol), params_(p), policy_(setup.features, setup.shape.num_actions),
        phi_(setup.shape.num_features), probs_(setup.shape.num_actions), state_(setup.shape.state_dim),
        obs_(setup.shape.observation_dim) {}
  bool train_iteration(Environment& env, const FeatureMap& features, Rng& rng) override {
    for (int k = 0; k < protocol_.samples_per_iteration; ++k) {
      env.sample_state(rng, state_);
      env.set_state(state_);
      env.observe(obs_);
      features.compute(obs_, phi_);
      policy_.gibbs().probabilities(phi_, probs_);
      const int a = GibbsPolicy::sample(probs_, rng);
      const StepResult r = env.step(a, obs_);
      // reward is rare, so credit the move toward the goal a little on every right step too
      policy_.gibbs().ascend(phi_, a, probs_, params_.step * (r.reward + (a == 1 ? 0.1 : 0.0)));
      ++samples_;
    }
    return true;
  }
  const Policy& policy() const override { return policy_; }
  long long total_samples() const override { return samples_; }

 private:
  ProtocolParams protocol_;
  ChaserParams params_;
  FeatureGibbsPolicy policy_;
  Eigen::VectorXd phi_, probs_;
  std::vector<double> state_, obs_;
  long long samples_ = 0;
};

void register_toys() {
  static const bool once = [] {
    register_environment(environment_entry<CorridorParams, Corridor>("corridor", "analytic", "a toy corridor"));
    Task task;
    task.id = "corridor";
    task.title = "toy corridor (tests/test_user_view.cc)";
    task.protocol = {200, 5, 0.9, 100, {}, 20, 0};
    RbfAxis cells;
    cells.centers = {0, 1, 2, 3, 4, 5};
    task.features.axes = {cells};
    task.features.sigma = 0.5;
    task.metrics = {"mean_steps", "success_rate"};
    task.cost = {7, 10};
    register_task(task);
    register_algorithm(algorithm_entry<ChaserParams>(
        "reward-chaser", "toy policy gradient without a critic",
        [](const AlgorithmSetup& setup, const ChaserParams& p) { return std::make_unique<RewardChaser>(setup, p); }));
    return true;
  }();
  (void)once;
}

TEST(UserView, RegisteredToysRunThroughTheRunnerIntoRecordsAndTables) {
  register_toys();
  const ExperimentSpec spec = make_experiment("corridor", "analytic", "reward-chaser", {}, {{"runs", "3"}});
  EXPECT_EQ(spec.iterations, 5);  // the toy task's protocol
  EXPECT_EQ(spec.protocol.samples_per_iteration, 200);
  const std::string dir = cipg::testing::make_temp_dir("user_view");
  RunnerOptions options;
  options.threads = 2;
  options.progress = false;
  const JobsOutcome outcome = execute_jobs({{spec, dir + "/corridor"}}, options, false, /*figures=*/false);
  ASSERT_TRUE(outcome.complete);
  ASSERT_EQ(outcome.runs[0].size(), 3u);
  for (const RunResult& r : outcome.runs[0]) {
    ASSERT_EQ(r.iterations.size(), 6u);
    EXPECT_TRUE(std::isnan(r.iterations[0].theta_norm));  // no critic: recorded as missing, not 0
    EXPECT_LT(r.iterations.back().mean_steps, r.iterations.front().mean_steps);  // it learns to walk right
    EXPECT_EQ(r.iterations.back().success_rate, 1.0);
    ASSERT_NE(r.final_policy.array("u"), nullptr);
    EXPECT_EQ(r.final_policy.array("u")->rows(), 7);
  }
  for (const char* file : {"config.toml", "raw.csv", "runs.csv", "summary.csv", "runs/run_000.json",
                           "policies/run_002.json", "STATUS"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/corridor/" + file)) << file;
  EXPECT_EQ(cipg::testing::read_text(dir + "/corridor/STATUS"), "complete\n");
  // the task's feature parameters are absent, the toy environment's are resolved into the config
  const std::string config = cipg::testing::read_text(dir + "/corridor/config.toml");
  EXPECT_NE(config.find("algorithm = \"reward-chaser\""), std::string::npos) << config;
  EXPECT_NE(config.find("length = 5"), std::string::npos) << config;
  // the algorithm's own parameter, and none of the actor-critics'
  EXPECT_NE(config.find("chaser_step = 0.1"), std::string::npos) << config;
  EXPECT_EQ(config.find("beta0"), std::string::npos) << config;
  // resuming reads the records back through the same registries
  const JobsOutcome again = execute_jobs({{spec, dir + "/corridor"}}, options, true, false);
  EXPECT_EQ(again.reused, 3u);
  EXPECT_EQ(again.computed, 0u);
  std::filesystem::remove_all(dir);
}

TEST(UserView, DuplicateRegistrationsAreRefused) {
  register_toys();
  EXPECT_THROW(register_task(find_task("corridor")), std::invalid_argument);
  EXPECT_THROW(register_algorithm(find_algorithm("reward-chaser")), std::invalid_argument);
  EXPECT_THROW(register_environment(find_environment("corridor", "analytic")), std::invalid_argument);
}

}  // namespace
