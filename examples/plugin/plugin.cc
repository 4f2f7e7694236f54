// A cipg plug-in (docs/extending.md): an environment, its task, a policy kind and an algorithm
// with its own parameter, registered into the `cipg` executable by
//   cipg --plugin ./libcipg_example_plugin.so run --env puck --algorithm random-search -s search_sigma=0.5
// Every subcommand then sees them: envs, algorithms, run, sweep, render, rollout, compare.
#include <cipg/algorithms/algorithm.h>
#include <cipg/algorithms/policy_kind.h>
#include <cipg/cli/plugin.h>
#include <cipg/core/error.h>
#include <cipg/envs/registry.h>
#include <cipg/tasks/task.h>

#include <algorithm>
#include <memory>

namespace {

// ---- 1. The environment: a puck on a rail, pushed left, not at all, or right; it must reach
// x >= 1 (the goal). State and observation (x, v); reward -1 per step.
struct PuckParams {
  double dt = 0.1;       // s per step
  double force = 1.0;    // acceleration of a push, m/s^2
  int max_episode_steps = 200;
  void bind(cipg::ParamList& p) {
    p.real("dt", dt, "s", "time per step", {1e-3, 1});
    p.real("force", force, "m/s^2", "acceleration of a push", {0, 100});
    p.integer("max_episode_steps", max_episode_steps, "steps", "truncation limit", {1, 100000});
  }
};

class Puck final : public cipg::Environment {
 public:
  explicit Puck(const PuckParams& p) : p_(p) {
    spec_.id = "puck";
    spec_.backend = "analytic";
    spec_.state = {{"x", "v"}, {"m", "m/s"}, {-2, -3}, {1, 3}};
    spec_.observation = spec_.state;
    spec_.action_names = {"left", "none", "right"};
    spec_.input_name = "push";
    spec_.input_unit = "m/s^2";
    spec_.max_episode_steps = p.max_episode_steps;
    spec_.goal = cipg::EnvSpec::Goal::kReach;
  }
  const cipg::EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> s) const override { s[0] = x_, s[1] = v_; }
  void observe(std::span<double> o) const override { o[0] = x_, o[1] = v_; }
  void sample_state(cipg::Rng& rng, std::span<double> s) const override {  // training states
    s[0] = rng.uniform(-2, 1), s[1] = rng.uniform(-3, 3);
  }
  void describe(cipg::Scene& scene) const override {
    scene.view_min = {-2.2, -0.6}, scene.view_max = {1.4, 0.6};
    scene.rect({-0.5, -0.1}, {1.7, 0.02}, 0, {0.3f, 0.3f, 0.3f, 1});  // the rail
    scene.rect({1, 0.15}, {0.01, 0.25}, 0, {0.1f, 0.6f, 0.1f, 1});    // the goal post
    scene.circle({x_, 0}, 0.08, {0.8f, 0.2f, 0.1f, 1});                // the puck
  }

 protected:
  void sample_start_state(cipg::Rng& rng, std::span<double> s) const override { s[0] = rng.uniform(-1.5, -1), s[1] = 0; }
  void write_state(std::span<const double> s) override { x_ = s[0], v_ = s[1]; }
  cipg::StepResult advance(int action) override {
    cipg::StepResult r;
    r.applied_input = (action - 1) * p_.force;
    v_ = std::clamp(v_ + r.applied_input * p_.dt, -3.0, 3.0);
    x_ = std::max(x_ + v_ * p_.dt, -2.0);
    if (x_ == -2.0) v_ = std::max(v_, 0.0);  // the left stop
    r.terminated = x_ >= 1;
    r.reward = -1;
    return r;
  }

 private:
  PuckParams p_;
  cipg::EnvSpec spec_;
  double x_ = -1, v_ = 0;
};

// ---- 2. Its task: the protocol (m, iterations, gamma, beta_c, xi, evaluation episodes, step
// cap), the features the paper's algorithms use on it, and what it reports.
cipg::Task puck_task() {
  cipg::Task t;
  t.id = "puck";
  t.title = "a puck pushed along a rail to x = 1 (examples/plugin)";
  t.protocol = {500, 10, 0.95, 1000, {}, 20, 0};
  cipg::RbfAxis x, v;
  x.component = 0, x.centers = {-2, -1, 0, 1};
  v.component = 1, v.centers = {-1, 0, 1}, v.scale = 3;
  t.features.axes = {x, v};
  t.features.sigma = 0.5;
  t.metrics = {"mean_steps", "success_rate", "mean_return"};
  t.cost = {13, 30};
  return t;
}

// ---- 3. A policy kind: a = argmax_a (W^T [1, obs])_a, deterministic (W: (obs dim + 1) x actions).
class LinearPolicy final : public cipg::Policy {
 public:
  explicit LinearPolicy(Eigen::MatrixXd w) : w_(std::move(w)) {}
  int num_actions() const override { return static_cast<int>(w_.cols()); }
  int act(std::span<const double> obs, cipg::Rng&, std::span<double> s) const override { return mode(obs, s); }
  int mode(std::span<const double> obs, std::span<double>) const override {
    int best = 0;
    double best_score = 0;
    for (int a = 0; a < num_actions(); ++a) {
      double score = w_(0, a);
      for (size_t i = 0; i < obs.size(); ++i) score += w_(static_cast<Eigen::Index>(i) + 1, a) * obs[i];
      if (a == 0 || score > best_score) best = a, best_score = score;
    }
    return best;
  }
  cipg::PolicyData data() const override { return {"linear-argmax", {}, {{"w", w_}}}; }
  double parameter_norm() const override { return w_.norm(); }
  std::unique_ptr<cipg::Policy> clone() const override { return std::make_unique<LinearPolicy>(*this); }
  const Eigen::MatrixXd& weights() const { return w_; }

 private:
  Eigen::MatrixXd w_;
};

cipg::PolicyKindEntry linear_kind() {
  cipg::PolicyKindEntry e;
  e.name = "linear-argmax";
  e.summary = "deterministic argmax of a linear score of [1, observation] (examples/plugin)";
  e.make = [](const cipg::PolicyData& d, const cipg::PolicyContext& c) -> std::unique_ptr<cipg::Policy> {
    const Eigen::MatrixXd* w = d.array("w");
    cipg::require_input(w && w->rows() == c.env->observation.dim() + 1 && w->cols() == c.env->num_actions(),
                        "a linear-argmax policy needs an array 'w' of (observation dim + 1) x actions");
    return std::make_unique<LinearPolicy>(*w);
  };
  return e;
}

// ---- 4. An algorithm with its own parameter: random search on the linear policy. Each trial
// perturbs the best weights uniformly in [-search_sigma, search_sigma] and keeps the trial if its
// return beats the best's on the same start (both episodes from one seed); the protocol's m
// samples per iteration are the steps of these episodes.
struct SearchParams {
  double sigma = 0.5;
  void bind(cipg::ParamList& p) {
    p.real("search_sigma", sigma, "", "half-width of the uniform weight perturbation", {1e-6, 100});
  }
};

class RandomSearch final : public cipg::Algorithm {
 public:
  RandomSearch(const cipg::AlgorithmSetup& setup, const SearchParams& p)
      : budget_(setup.protocol.samples_per_iteration), sigma_(p.sigma),
        best_(Eigen::MatrixXd::Zero(setup.shape.observation_dim + 1, setup.shape.num_actions)),
        obs_(static_cast<size_t>(setup.shape.observation_dim)) {}

  bool train_iteration(cipg::Environment& env, const cipg::FeatureMap&, cipg::Rng& rng) override {
    int left = budget_;
    while (left > 0) {
      Eigen::MatrixXd trial = best_.weights();
      for (Eigen::Index i = 0; i < trial.size(); ++i) trial(i) += rng.uniform(-sigma_, sigma_);
      const uint64_t seed = rng.next_u64();
      const double best_return = episode_return(env, best_, seed, left);
      const double trial_return = episode_return(env, LinearPolicy(trial), seed, left);
      if (trial_return > best_return) best_ = LinearPolicy(trial);
    }
    samples_ += budget_;
    return true;
  }
  const cipg::Policy& policy() const override { return best_; }
  long long total_samples() const override { return samples_; }

 private:
  // the return of one episode from `seed`, at most `left` steps (taken from the budget)
  double episode_return(cipg::Environment& env, const LinearPolicy& pi, uint64_t seed, int& left) {
    env.reset(seed, obs_);
    double total = 0;
    for (bool done = false; !done && left > 0; --left) {
      const cipg::StepResult r = env.step(pi.mode(obs_, {}), obs_);
      total += r.reward;
      done = r.done();
    }
    return total;
  }

  int budget_;
  double sigma_;
  LinearPolicy best_;
  std::vector<double> obs_;
  long long samples_ = 0;
};

void register_puck() {
  cipg::register_environment(cipg::environment_entry<PuckParams, Puck>("puck", "analytic", "a puck on a rail"));
  cipg::register_task(puck_task());
  cipg::register_policy_kind(linear_kind());
  cipg::register_algorithm(cipg::algorithm_entry<SearchParams>(
      "random-search", "random search on a deterministic linear policy (examples/plugin)",
      [](const cipg::AlgorithmSetup& setup, const SearchParams& p) { return std::make_unique<RandomSearch>(setup, p); }));
}

}  // namespace

CIPG_PLUGIN(register_puck)
