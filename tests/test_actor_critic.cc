// The Gibbs actor, the i.i.d. actor-critic learners and their evaluation.
#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/actor_critic.h"
#include "algorithms/evaluation.h"
#include "algorithms/features.h"
#include "algorithms/gibbs_kind.h"
#include "algorithms/policy.h"
#include "envs/chain_walk/chain_walk.h"
#include "envs/registry.h"
#include "tasks/task.h"
#include "experiments/experiment.h"
#include "experiments/runner.h"

namespace cipg {
namespace {

Eigen::MatrixXd random_matrix(int r, int c, uint64_t seed) {
  Rng rng(seed);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = rng.uniform(-2, 2);
  return m;
}

TEST(GibbsPolicy, ProbabilitiesSumToOneAndFollowTheLogits) {
  GibbsPolicy pi(5, 3);
  pi.parameters() = random_matrix(5, 3, 1);
  Eigen::VectorXd phi = random_matrix(5, 1, 2), probs(3);
  pi.probabilities(phi, probs);
  EXPECT_NEAR(probs.sum(), 1.0, 1e-15);
  const Eigen::VectorXd logits = pi.parameters().transpose() * phi;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(std::log(probs(a) / probs(b)), logits(a) - logits(b), 1e-12);
  // huge logits do not overflow (max-logit subtraction)
  pi.parameters() *= 1e4;
  pi.probabilities(phi, probs);
  EXPECT_TRUE(probs.allFinite());
  EXPECT_NEAR(probs.sum(), 1.0, 1e-15);
}

// psi(s, a) is the gradient of log pi_u(a|s): central differences with h = 1e-6 agree to 1e-8
// (their truncation error is O(h^2) ~ 1e-12 times the third derivative; measured 3e-10).
TEST(GibbsPolicy, CompatibleFeaturesAreTheScoreFunction) {
  const int n = 4, m = 3;
  GibbsPolicy pi(n, m);
  pi.parameters() = random_matrix(n, m, 3);
  const Eigen::VectorXd phi = random_matrix(n, 1, 4);
  Eigen::VectorXd probs(m);
  pi.probabilities(phi, probs);
  Eigen::MatrixXd psi(n, m);
  for (int a = 0; a < m; ++a) {
    pi.compatible_features(phi, a, probs, psi);
    for (int i = 0; i < n; ++i)
      for (int b = 0; b < m; ++b) {
        GibbsPolicy plus = pi, minus = pi;
        const double h = 1e-6;
        plus.parameters()(i, b) += h;
        minus.parameters()(i, b) -= h;
        Eigen::VectorXd pp(m), pm(m);
        plus.probabilities(phi, pp);
        minus.probabilities(phi, pm);
        const double fd = (std::log(pp(a)) - std::log(pm(a))) / (2 * h);
        EXPECT_NEAR(psi(i, b), fd, 1e-8) << a << " " << i << " " << b;
      }
    // ascend() adds step * psi without forming it
    GibbsPolicy stepped = pi;
    stepped.ascend(phi, a, probs, 0.5);
    EXPECT_LT((stepped.parameters() - pi.parameters() - 0.5 * psi).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(GibbsPolicy, SamplingFollowsTheProbabilities) {
  Eigen::VectorXd probs(3);
  probs << 0.2, 0.5, 0.3;
  Rng rng(5);
  int counts[3] = {0, 0, 0};
  const int n = 100000;
  for (int i = 0; i < n; ++i) ++counts[GibbsPolicy::sample(probs, rng)];
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(counts[a] / double(n), probs(a), 0.006);  // 4 binomial standard errors
}

// TD(0) with one-hot (tabular) features under the uniform policy converges to V^pi of the exact
// tabular model (V^pi ranges 0.10..3.04). Measured max |v - V^pi| over the 20 states: 0.595 after
// 20000 i.i.d. samples, 0.210 after 1e5, 0.108 after 4e5 (the step size is then still
// 0.1 * 1000 / (1000 + 400000^(2/3)) = 0.016, so the remaining error is sampling noise).
// Bound 0.2 at 4e5 samples, and the error must have shrunk since 20000.
TEST(Td0Critic, ConvergesToTheTabularValueOfAFixedPolicy) {
  ChainWalk env;
  const ChainTabular model = env.tabular();
  const Eigen::VectorXd left = Eigen::VectorXd::Constant(20, 0.5);
  const Eigen::VectorXd v_pi = chain_policy_value(model, left, 0.9);
  Td0Critic critic(20, {});
  Rng rng(17);
  env.seed(18);
  Eigen::VectorXd phi(20), next(20);
  double s[1], o[1];
  double early = 0;
  for (int k = 1; k <= 400000; ++k) {
    env.sample_state(rng, {s, 1});
    env.set_state({s, 1});
    const StepResult r = env.step(rng.bernoulli(0.5) ? kChainLeft : kChainRight, {o, 1});
    phi.setZero();
    next.setZero();
    phi(static_cast<int>(s[0]) - 1) = 1;
    next(static_cast<int>(o[0]) - 1) = 1;
    ASSERT_TRUE(critic.update(phi, r.reward, 0.9, next));
    if (k == 20000) early = (critic.theta() - v_pi).cwiseAbs().maxCoeff();
  }
  const double late = (critic.theta() - v_pi).cwiseAbs().maxCoeff();
  EXPECT_LT(late, 0.2);
  EXPECT_LT(late, early);
}

// CIPG-RRC on the chain with the paper's parameters (SPEC defaults), runs 0-9 of master seed 1,
// 20 iterations. Measured mean P(optimal action | s) after 20 iterations: >= 0.971 in states 1-8
// and 13-20, 0.869 and 0.915 in states 9 and 12, 0.646 and 0.668 in the middle states 10 and 11,
// where V* has its kink and the sigma = 4 RBFs cannot separate the two sides (so the paper's
// "near optimal" holds away from the middle only). Bounds: 0.95, 0.8 and 0.55. The mean MSE
// against V* falls from 26.4 (iteration 1) to 0.76 (2) and 0.157 (20).
TEST(Cipg, LearnsTheChainsOptimalPolicyAwayFromTheMiddle) {
  ExperimentSpec spec = make_experiment("chain", "analytic", "cipg-rrc", {}, {{"runs", "10"}});
  std::vector<std::vector<double>> p_opt(20);
  std::vector<double> mse1, mse2, mse20;
  for (int run = 0; run < spec.runs; ++run) {
    const RunResult r = run_experiment(spec, run, {});
    ASSERT_FALSE(r.diverged);
    ASSERT_EQ(r.iterations.size(), 21u);
    const auto& left = r.iterations[20].left_probability;
    for (int s = 0; s < 20; ++s) p_opt[s].push_back(s < 10 ? left[s] : 1 - left[s]);
    mse1.push_back(r.iterations[1].mse_vstar);
    mse2.push_back(r.iterations[2].mse_vstar);
    mse20.push_back(r.iterations[20].mse_vstar);
  }
  auto mean = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
  };
  for (int s = 1; s <= 20; ++s) {
    const double bound = (s <= 8 || s >= 13) ? 0.95 : (s == 9 || s == 12) ? 0.8 : 0.55;
    EXPECT_GT(mean(p_opt[s - 1]), bound) << "state " << s;
  }
  EXPECT_LT(mean(mse2), mean(mse1));
  EXPECT_LT(mean(mse20), mean(mse2));
  EXPECT_LT(mean(mse20), 0.4);
}

TEST(ActorCritic, CipgResetsItsCriticEachIterationAndRlstdPgDoesNot) {
  auto env = make_environment("chain");
  const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
  for (const std::string name : {"c-pg", "rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
    AlgorithmSetup setup = task_algorithm_setup(find_algorithm(name), find_task("chain"), env->spec(), features);
    setup.protocol.samples_per_iteration = 100;
    const auto ac = find_algorithm(name).make(setup);
    Rng rng = training_streams(3, *env);
    ASSERT_TRUE(ac->train_iteration(*env, *features, rng));
    ASSERT_TRUE(ac->train_iteration(*env, *features, rng));
    const bool cipg = name == "cipg-rrc" || name == "cipg-frrc";
    EXPECT_EQ(ac->critic()->samples(), cipg ? 100 : 200) << name;
    EXPECT_EQ(ac->total_samples(), 200);
  }
}

// The three step-size clocks against each other, bit for bit. With one sample per iteration the
// sample clock and the iteration clock count the same t; the restart clock counts 0 at every sample,
// i.e. beta_t = beta0 throughout, which the sample clock gives when beta_c is so large that
// beta_c + t rounds to beta_c. With 100 samples per iteration the restart clock equals the sample
// clock in the first iteration and not after it.
TEST(ActorCritic, TheStepSizeClocksCountSamplesIterationsOrSamplesSinceTheIterationBegan) {
  auto env = make_environment("chain");
  const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
  using Clock = ActorCriticParams::BetaClock;
  auto policy_after = [&](const std::string& name, Clock clock, int m, int iterations, double beta_c) {
    AlgorithmSetup setup = task_algorithm_setup(find_algorithm(name), find_task("chain"), env->spec(), features);
    setup.protocol.samples_per_iteration = m;
    auto& p = setup.options.as<ActorCriticParams>();
    p.beta_clock = clock;
    p.beta_c = beta_c;
    const auto ac = find_algorithm(name).make(setup);
    Rng rng = training_streams(5, *env);
    std::vector<Eigen::MatrixXd> u;
    for (int i = 0; i < iterations; ++i) {
      EXPECT_TRUE(ac->train_iteration(*env, *features, rng));
      u.push_back(dynamic_cast<const FeatureGibbsPolicy&>(ac->policy()).gibbs().parameters());
    }
    return u;
  };
  for (const std::string name : {"c-pg", "cipg-rrc"}) {
    const auto sample = policy_after(name, Clock::kSample, 1, 30, 100);
    EXPECT_EQ(policy_after(name, Clock::kIteration, 1, 30, 100), sample) << name;
    EXPECT_EQ(policy_after(name, Clock::kRestart, 1, 30, 100), policy_after(name, Clock::kSample, 1, 30, 1e300))
        << name;
    EXPECT_NE(policy_after(name, Clock::kRestart, 1, 30, 100), sample) << name;
    const auto restart = policy_after(name, Clock::kRestart, 100, 2, 100);
    const auto by_sample = policy_after(name, Clock::kSample, 100, 2, 100);
    EXPECT_EQ(restart[0], by_sample[0]) << name;
    EXPECT_NE(restart[1], by_sample[1]) << name;
  }
}

// Absurd settings force both fault kinds: a denominator threshold of 1 flags the first
// 1 + v^T P u below 1; a TD(0) step size of 1e6 makes the c-PG critic blow up to infinity.
TEST(ActorCritic, AbsurdSettingsAreRecordedAsFaults) {
  auto env = make_environment("chain");
  const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
  const ProtocolParams protocol = find_task("chain").protocol_params();
  ActorCriticParams p = find_task("chain").algorithm_options(find_algorithm("cipg-rrc")).as<ActorCriticParams>();
  p.critic.min_denominator = 1;
  ActorCritic critic_fault(ActorCriticVariant::kCipgRrc, protocol, p, algorithm_shape(env->spec(), *features), features);
  Rng rng = training_streams(1, *env);
  EXPECT_FALSE(critic_fault.train_iteration(*env, *features, rng));
  EXPECT_EQ(critic_fault.fault().iteration, 1);
  EXPECT_EQ(critic_fault.fault().source, "critic");
  EXPECT_EQ(critic_fault.fault().fault.kind, NumericalFault::Kind::kSmallDenominator);
  EXPECT_GE(critic_fault.fault().fault.sample, 0);
  EXPECT_LT(critic_fault.fault().fault.sample, protocol.samples_per_iteration);  // counted within the iteration
  EXPECT_FALSE(critic_fault.train_iteration(*env, *features, rng));  // a faulted learner stays stopped

  p = find_task("chain").algorithm_options(find_algorithm("c-pg")).as<ActorCriticParams>();
  p.critic.td_alpha0 = 1e6;
  ActorCritic blow_up(ActorCriticVariant::kCpg, protocol, p, algorithm_shape(env->spec(), *features), features);
  rng = training_streams(1, *env);
  EXPECT_FALSE(blow_up.train_iteration(*env, *features, rng));
  EXPECT_EQ(blow_up.fault().source, "critic");
  EXPECT_EQ(blow_up.fault().fault.kind, NumericalFault::Kind::kNonFinite);
  EXPECT_NE(blow_up.fault().describe().find("critic fault in iteration 1: non-finite value"), std::string::npos);
}

// A walker that moves +10 per step from a start in [0, 1), terminal at x >= 45 (after 5 steps);
// i.i.d. training states lie in [500, 600] (never terminal). It records the state before each step.
class Walker final : public Environment {
 public:
  explicit Walker(int max_steps) {
    spec_.id = "walker";
    spec_.backend = "analytic";
    spec_.state = {{"x"}, {""}, {0}, {1000}};
    spec_.observation = spec_.state;
    spec_.action_names = {"a", "b"};
    spec_.max_episode_steps = max_steps;
    spec_.goal = EnvSpec::Goal::kReach;
  }
  const EnvSpec& spec() const override { return spec_; }
  void get_state(std::span<double> s) const override { s[0] = x_; }
  void observe(std::span<double> o) const override { o[0] = x_; }
  void sample_state(Rng& rng, std::span<double> s) const override { s[0] = rng.uniform(500, 600); }
  void describe(Scene&) const override {}
  std::vector<double> before;  // the state at each step

 protected:
  void sample_start_state(Rng& rng, std::span<double> s) const override { s[0] = rng.uniform(0, 1); }
  void write_state(std::span<const double> s) override { x_ = s[0]; }
  StepResult advance(int) override {
    before.push_back(x_);
    x_ += 10;
    StepResult r;
    r.terminated = x_ >= 45 && x_ < 500;
    r.reward = r.terminated ? 0.0 : -1.0;
    return r;
  }

 private:
  EnvSpec spec_;
  double x_ = 0;
};

// The recorded pre-step states of `iterations` iterations of c-pg with m samples each.
std::vector<double> walker_samples(const ActorCriticParams& p, int max_steps, int m, int iterations) {
  Walker env(max_steps);
  const auto rbf = std::make_shared<RbfFeatures>(std::vector<std::vector<double>>{{0.0, 0.5}},
                                                 Eigen::VectorXd::Constant(1, 100.0), 1.0, true);
  const RbfFeatures& features = *rbf;
  ProtocolParams protocol;
  protocol.samples_per_iteration = m;
  ActorCritic ac(ActorCriticVariant::kCpg, protocol, p, algorithm_shape(env.spec(), features), rbf);
  Rng rng = training_streams(7, env);
  for (int i = 0; i < iterations; ++i) EXPECT_TRUE(ac.train_iteration(env, features, rng));
  EXPECT_EQ(env.before.size(), static_cast<size_t>(m * iterations));
  return env.before;
}

bool is_start(double x) { return x >= 0 && x < 1; }

// sampling = trajectory: consecutive samples chain s' -> s until the episode ends by termination
// (5 steps here), by the environment's step limit, or by trajectory_length; every new episode
// starts from the start distribution, and every iteration starts a new one. The default, i.i.d.,
// draws every state from the training distribution.
TEST(ActorCritic, TrajectorySamplingChainsStatesAndResetsFromTheStartDistribution) {
  ActorCriticParams p;
  std::vector<double> iid = walker_samples(p, 100, 20, 1);
  for (double x : iid) EXPECT_TRUE(x >= 500 && x <= 600) << x;

  p.sampling = ActorCriticParams::Sampling::kTrajectory;
  // termination after 5 steps: starts at samples 0, 5, 10, ...; within an episode s_k = s_{k-1} + 10
  std::vector<double> term = walker_samples(p, 100, 12, 1);
  for (size_t k = 0; k < term.size(); ++k) {
    if (k % 5 == 0) {
      EXPECT_TRUE(is_start(term[k])) << k << " " << term[k];
    } else {
      EXPECT_EQ(term[k], term[k - 1] + 10) << k;
    }
  }
  EXPECT_NE(term[0], term[5]);  // each reset draws a new start state
  // truncation at the environment's limit of 3 steps (not terminal) also starts a new episode
  std::vector<double> trunc = walker_samples(p, 3, 9, 1);
  for (size_t k = 0; k < trunc.size(); ++k) EXPECT_EQ(is_start(trunc[k]), k % 3 == 0) << k;
  // trajectory_length = 2 cuts earlier than both
  p.trajectory_length = 2;
  std::vector<double> cut = walker_samples(p, 100, 8, 1);
  for (size_t k = 0; k < cut.size(); ++k) {
    EXPECT_EQ(is_start(cut[k]), k % 2 == 0) << k;
    if (k % 2 == 1) {
      EXPECT_EQ(cut[k], cut[k - 1] + 10) << k;
    }
  }
  // every iteration starts a new episode: 2 iterations of 3 samples restart at sample 3
  p.trajectory_length = 0;
  std::vector<double> two = walker_samples(p, 100, 3, 2);
  for (size_t k = 0; k < two.size(); ++k) EXPECT_EQ(is_start(two[k]), k % 3 == 0) << k;
}

// The acrobot's protocol samples along trajectories with psi at the behaviour policy (its task's
// algorithm_settings), gamma 0.99, xi = 100 for RLSTD-PG and 0.1 for the CIPG critics; -s
// overrides it; the paper's tasks and the cart-pole keep i.i.d. samples and psi at u.
TEST(ActorCritic, TheAcrobotProtocolSamplesAlongTrajectories) {
  for (const std::string name : {"c-pg", "rlstd-pg", "cipg-rrc", "cipg-frrc"}) {
    const ActorCriticParams p = find_task("acrobot").algorithm_options(find_algorithm(name)).as<ActorCriticParams>();
    EXPECT_EQ(p.sampling, ActorCriticParams::Sampling::kTrajectory) << name;
    EXPECT_EQ(p.trajectory_length, 0) << name;
    EXPECT_EQ(find_task("acrobot").protocol_params().gamma, 0.99);
    EXPECT_EQ(p.beta0, 0.1);
    EXPECT_EQ(p.beta_c, 1000);
    EXPECT_EQ(p.psi_policy, ActorCriticParams::PsiPolicy::kBehaviour);
    EXPECT_EQ(p.critic.xi, name == "rlstd-pg" ? 100.0 : name == "c-pg" ? 1e-4 : 0.1) << name;
    for (const std::string other : {"chain", "pendulum", "mountain_car", "cartpole"}) {
      const ActorCriticParams q = find_task(other).algorithm_options(find_algorithm(name)).as<ActorCriticParams>();
      EXPECT_EQ(q.sampling, ActorCriticParams::Sampling::kIid) << other;
      EXPECT_EQ(q.psi_policy, ActorCriticParams::PsiPolicy::kCurrent) << other;
    }
  }
  const ExperimentSpec iid = make_experiment("acrobot", "analytic", "c-pg", {}, {{"sampling", "iid"}});
  EXPECT_EQ(iid.algorithm_params.as<ActorCriticParams>().sampling, ActorCriticParams::Sampling::kIid);
}

TEST(Evaluation, CountsStepsAndSuccessesOfTheEpisodes) {
  auto env = make_environment("mountain_car", "analytic", {{"max_episode_steps", "300"}});
  auto features = make_task_features(env->spec());
  GibbsPolicy reverse(features->dim(), 3);
  reverse.parameters().col(0).setConstant(50);  // always reverse: it rocks near the left wall, never the goal
  const EpisodeStats st = evaluate_policy(*env, *features, reverse, 20, 1, true);
  EXPECT_EQ(st.episodes, 20);
  EXPECT_EQ(st.mean_steps, 300);  // every episode truncated at the limit
  EXPECT_EQ(st.success_rate, 0);
  GibbsPolicy uniform(features->dim(), 3);
  EXPECT_EQ(evaluate_policy(*env, *features, uniform, 20, 1, false).mean_steps,
            evaluate_policy(*env, *features, uniform, 20, 1, false).mean_steps);  // seeded
  // a pendulum that never fails within the limit is a success
  auto pend = make_environment("pendulum", "analytic", {{"max_episode_steps", "5"}, {"noise_amplitude", "0"}});
  auto pf = make_task_features(pend->spec());
  GibbsPolicy none(pf->dim(), 3);
  none.parameters().col(1).setConstant(50);  // always "no force" from a near-upright start
  const EpisodeStats ps = evaluate_policy(*pend, *pf, none, 10, 2, true);
  EXPECT_EQ(ps.mean_steps, 5);
  EXPECT_EQ(ps.success_rate, 1);
}

}  // namespace
}  // namespace cipg
