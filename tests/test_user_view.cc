// The suite as a user extends it: a toy environment, its task entry and a toy algorithm are
// registered from this file, outside the library, and run through cipg's own runner, evaluation,
// records and tables; a user's problem with its own SIMD kernel (tests/user_problem.h) runs through
// the batch engine. Nothing in envs/, algorithms/, tasks/ or experiments/ names them.
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <sstream>
#include <vector>

#include "algorithms/algorithm.h"
#include "algorithms/gibbs_kind.h"
#include "envs/batch_env.h"
#include "envs/registry.h"
#include "envs/vector_env.h"
#include "experiments/jobs.h"
#include "tasks/task.h"
#include "tests/cli_harness.h"
#include "tests/user_problem.h"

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

// The user's kernel is the pair's batch for every consumer of the batch engine: the batch, the vector
// environment with Gymnasium's autoreset, and the evaluation engine's make_simd_batch. Its lanes
// equal N scalar environments bit for bit (the kernel repeats DriftEuler's operations).
TEST(UserView, AUsersProblemRunsItsOwnSimdKernelThroughTheBatchEngine) {
  user_problem::register_drift();
  constexpr int kEnvs = 37;
  const ParamMap params{{"max_episode_steps", "25"}};
  auto v = make_vector_environment("user_drift", "analytic", params, kEnvs);
  EXPECT_EQ(v->kind(), "simd");
  EXPECT_EQ(make_batch_environment("user_drift", "analytic", {}, 8)->kind(), "simd");
  EXPECT_NE(make_simd_batch(*make_environment("user_drift"), 8), nullptr);
  std::vector<std::unique_ptr<Environment>> envs;
  std::vector<std::optional<uint64_t>> seeds;
  std::vector<double> obs(2);
  for (int i = 0; i < kEnvs; ++i) {
    envs.push_back(make_environment("user_drift", "analytic", params));
    envs.back()->reset(static_cast<uint64_t>(40 + i), obs);
    seeds.emplace_back(40 + i);
  }
  v->reset(seeds);
  std::vector<bool> pending(kEnvs, false);
  std::vector<int64_t> actions(kEnvs);
  Rng draw(3);
  int ended = 0;
  for (int t = 0; t < 120; ++t) {
    for (auto& a : actions) a = static_cast<int64_t>(draw.uniform_int(3));
    v->step(actions);
    for (int i = 0; i < kEnvs; ++i) {
      const auto k = static_cast<size_t>(i);
      StepResult r;
      if (pending[k]) {
        envs[k]->reset(obs);  // next-step autoreset
        pending[k] = false;
      } else {
        r = envs[k]->step(static_cast<int>(actions[k]), obs);
        pending[k] = r.done();
        ended += r.done();
      }
      ASSERT_EQ(v->observations()[2 * k], obs[0]) << "step " << t << " env " << i;
      ASSERT_EQ(v->observations()[2 * k + 1], obs[1]) << "step " << t << " env " << i;
      ASSERT_EQ(v->rewards()[k], r.reward);
      ASSERT_EQ(v->terminated()[k] != 0, r.terminated);
      ASSERT_EQ(v->truncated()[k] != 0, r.truncated);
    }
  }
  EXPECT_GT(ended, kEnvs);  // episodes ended (both ways) and were restarted
}

}  // namespace
