// Policy kinds other than the paper's Gibbs policy: a deterministic linear-argmax kind registered
// from this file is rebuilt from its data, saved to and loaded from a policy file, drives a
// rollout, and is evaluated on the SIMD batch (lane by lane: it has no block path) with the same
// numbers as one episode at a time and as a hand-written loop.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "algorithms/evaluation.h"
#include "algorithms/gibbs_kind.h"
#include "algorithms/policy_kind.h"
#include "core/error.h"
#include "envs/registry.h"
#include "experiments/results_io.h"
#include "tests/cli_harness.h"

namespace cipg {
namespace {

// a = argmax_a (W^T [1, obs])_a, W: (obs dim + 1) x m; no probabilities, no block path.
class LinearArgmax final : public Policy {
 public:
  explicit LinearArgmax(Eigen::MatrixXd w) : w_(std::move(w)) {}
  int num_actions() const override { return static_cast<int>(w_.cols()); }
  int act(std::span<const double> obs, Rng&, std::span<double> scratch) const override { return mode(obs, scratch); }
  int mode(std::span<const double> obs, std::span<double>) const override {
    int best = 0;
    double best_score = -1e300;
    for (int a = 0; a < num_actions(); ++a) {
      double score = w_(0, a);
      for (size_t i = 0; i < obs.size(); ++i) score += w_(static_cast<Eigen::Index>(i) + 1, a) * obs[i];
      if (score > best_score) {
        best_score = score;
        best = a;
      }
    }
    return best;
  }
  PolicyData data() const override { return {"linear-argmax", {{"note", "test kind"}}, {{"w", w_}}}; }
  double parameter_norm() const override { return w_.norm(); }
  std::unique_ptr<Policy> clone() const override { return std::make_unique<LinearArgmax>(*this); }

 private:
  Eigen::MatrixXd w_;
};

void register_linear_argmax() {
  static const bool once = [] {
    PolicyKindEntry e;
    e.name = "linear-argmax";
    e.summary = "deterministic argmax of a linear score (tests/test_policy_kinds.cc)";
    e.make = [](const PolicyData& d, const PolicyContext& context) -> std::unique_ptr<Policy> {
      const Eigen::MatrixXd* w = d.array("w");
      require_input(w != nullptr, "a linear-argmax policy needs its array 'w'");
      require_input(w->rows() == context.env->observation.dim() + 1 && w->cols() == context.env->num_actions(),
                    "a linear-argmax policy of " + context.env->id + " needs " +
                        std::to_string(context.env->observation.dim() + 1) + " x " +
                        std::to_string(context.env->num_actions()) + " weights");
      return std::make_unique<LinearArgmax>(*w);
    };
    register_policy_kind(e);
    return true;
  }();
  (void)once;
}

// "push with the velocity" on the mountain car: thrust right when v > 0, left otherwise (reaches the goal)
Eigen::MatrixXd car_weights() {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(3, 3);  // [1, x, v] x {left, none, right}
  w(2, 0) = -1;
  w(2, 2) = 1;
  w(0, 1) = 1e-9;  // v = 0 exactly: coast
  return w;
}

TEST(PolicyKinds, ARegisteredKindIsRebuiltFromItsData) {
  register_linear_argmax();
  auto env = make_environment("mountain_car");
  PolicyContext context;
  context.env = &env->spec();
  const LinearArgmax original(car_weights());
  const auto rebuilt = make_policy(original.data(), context);
  EXPECT_TRUE(rebuilt->data() == original.data());
  EXPECT_DOUBLE_EQ(rebuilt->parameter_norm(), car_weights().norm());
  std::vector<double> probs(3);
  EXPECT_FALSE(rebuilt->probabilities(std::vector<double>{-0.5, 0.01}, probs, {}));  // it has none
  EXPECT_EQ(rebuilt->mode(std::vector<double>{-0.5, 0.01}, {}), 2);
  EXPECT_EQ(rebuilt->mode(std::vector<double>{-0.5, -0.01}, {}), 0);
  // a wrong size or an unknown kind is an input error naming what is valid
  PolicyData bad = original.data();
  bad.arrays[0].second = Eigen::MatrixXd::Zero(2, 3);
  EXPECT_THROW(make_policy(bad, context), InputError);
  bad.kind = "no-such-kind";
  try {
    make_policy(bad, context);
    ADD_FAILURE() << "an unknown kind was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("valid policy kinds: gibbs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("linear-argmax"), std::string::npos) << e.what();
  }
  EXPECT_THROW(register_policy_kind(find_policy_kind("linear-argmax")), std::invalid_argument);
}

TEST(PolicyKinds, BatchedEvaluationFallsBackLaneByLaneWithTheSameNumbers) {
  register_linear_argmax();
  auto env = make_environment("mountain_car", "analytic", {{"max_episode_steps", "400"}});
  const LinearArgmax policy(car_weights());
  EvaluationOptions one;
  one.batched = false;
  const EpisodeStats scalar = evaluate_policy(*env, policy, 37, 5, false, one);
  EvaluationOptions batched;
  const EpisodeStats reference = evaluate_policy(*env, policy, 37, 5, false, batched);
  for (int batch_size : {1, 8}) {  // lanes hand over to the next episode: the same numbers, bit for bit
    batched.batch_size = batch_size;
    const EpisodeStats b = evaluate_policy(*env, policy, 37, 5, false, batched);
    EXPECT_EQ(b.mean_steps, reference.mean_steps) << batch_size;
    EXPECT_EQ(b.success_rate, reference.success_rate) << batch_size;
    EXPECT_EQ(b.mean_return, reference.mean_return) << batch_size;
  }
  // the batch's vector cos differs from libm's by rounding (docs/determinism.md); with the same
  // start states and a deterministic rule the episodes agree to within a step or two
  EXPECT_NEAR(reference.mean_steps, scalar.mean_steps, 2.0);
  EXPECT_EQ(reference.success_rate, 1.0);  // pushing with the velocity reaches the goal
  EXPECT_EQ(scalar.success_rate, 1.0);
  // episode 0 by hand: start state from derive_seed(5, 2, 0)
  std::vector<double> obs(2);
  env->reset(derive_seed(5, 2, 0), obs);
  int steps = 0;
  double ret = 0;
  StepResult r;
  do {
    r = env->step(policy.mode(obs, {}), obs);
    ret += r.reward;
    ++steps;
  } while (!r.done());
  const EpisodeStats first = evaluate_policy(*env, policy, 1, 5, false, one);
  EXPECT_EQ(first.mean_steps, steps);
  EXPECT_EQ(first.mean_return, ret);
}

TEST(PolicyKinds, PolicyFilesOfAnyKindLoadBackAndDriveARollout) {
  register_linear_argmax();
  const std::string dir = testing::make_temp_dir("policy_kinds");
  const ExperimentSpec spec = make_experiment("mountain_car", "analytic", "c-pg", {}, {{"runs", "1"}});
  RunResult r;
  r.run = 0;
  r.iterations.resize(1);
  r.iterations[0].iteration = 3;
  r.final_policy = LinearArgmax(car_weights()).data();
  const std::filesystem::path path = policy_file_path(dir, 0);
  std::filesystem::create_directories(path.parent_path());
  write_policy_file(path, spec, r);
  const PolicyFile back = read_policy_file(path);
  EXPECT_EQ(back.policy.kind, "linear-argmax");
  EXPECT_TRUE(back.policy == r.final_policy);
  EXPECT_EQ(back.iterations, 3);
  auto env = make_environment("mountain_car");
  const auto policy = make_file_policy(back, env->spec());
  EXPECT_EQ(policy->mode(std::vector<double>{-0.5, 0.02}, {}), 2);
  // rollout: the file's policy drives the episode to the goal
  std::vector<double> obs(2);
  env->reset(11, obs);
  std::ostringstream csv;
  const RolloutSummary s = write_rollout_csv(*env, policy_actions(back, env->spec(), true, 1), 1000, csv);
  EXPECT_TRUE(s.terminated);
  // a file whose kind is not registered names the kinds that are
  std::string text = testing::read_text(path.string());
  const size_t at = text.find("\"linear-argmax\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 15, "\"unregistered\"");
  try {
    parse_policy_text(text, "edited.json");
    ADD_FAILURE() << "an unregistered kind was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("edited.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown policy kind 'unregistered'"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cipg
