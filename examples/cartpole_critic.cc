// A custom agent on the Bullet cart-pole (Gymnasium's CartPole-v1 on Bullet), built from the
// library's parts directly instead of a registered algorithm: RBF features, the RRC critic
// (sustainably l2-regularised recursive LSTD with gradient correction) and a one-step lookahead
// that uses the environment's set_state to try each action. Components: envs_bullet, algorithms.
#include <cipg/algorithms/critic.h>
#include <cipg/algorithms/features.h>
#include <cipg/envs/bullet/registry.h>
#include <cipg/envs/registry.h>

#include <Eigen/Dense>
#include <cstdio>
#include <vector>

int main() {
  cipg::register_bullet_environments();
  auto env = cipg::make_environment("cartpole", "bullet");
  const cipg::EnvSpec& spec = env->spec();
  const int d = spec.observation.dim();  // x, x_dot, theta, theta_dot
  const int state_dim = spec.state.dim();

  // Gaussian RBFs on (theta, theta_dot), scaled coordinates, with a constant feature first.
  const std::vector<double> centers = {-1, -0.5, 0, 0.5, 1};
  Eigen::VectorXd scale(2);
  scale << 0.21, 2.0;  // radians, radians per second
  cipg::RbfFeatures features({centers, centers}, scale, /*sigma=*/0.5, /*constant=*/true, {2, 3});
  const int n = features.dim();

  cipg::CriticParams params;
  params.xi = 1e-3;
  cipg::GradientCorrectionCritic critic(n, cipg::GradientCorrectionCritic::Regularization::kEveryCoordinate, params);
  const double gamma = 0.95;

  // 1. Policy evaluation of the random policy from i.i.d. samples (draw s, set it, act, read s').
  cipg::Rng rng(3);
  std::vector<double> state(static_cast<size_t>(state_dim)), obs(static_cast<size_t>(d)), next(obs.size());
  Eigen::VectorXd phi(n), phi_next(n);
  for (int k = 0; k < 2000; ++k) {
    env->sample_state(rng, state);
    env->set_state(state);
    env->observe(obs);
    const cipg::StepResult r = env->step(rng.uniform_int(spec.num_actions()), next);
    features.compute(obs, phi);
    features.compute(next, phi_next);
    if (!critic.update(phi, r.reward, gamma * r.discount(), phi_next)) {
      std::printf("critic fault: %s\n", critic.fault().describe().c_str());
      return 1;
    }
  }
  std::printf("RRC critic on %d features after %lld samples, V(upright) = %.3f\n", n, critic.samples(),
              [&] { std::vector<double> o(obs.size(), 0.0); features.compute(o, phi); return critic.value(phi); }());

  // 2. Control: in each state try every action from a copy of the state, take the best r + gamma V(s').
  double total = 0;
  for (int episode = 0; episode < 5; ++episode) {
    env->reset(static_cast<uint64_t>(100 + episode), obs);
    int steps = 0;
    for (bool done = false; !done; ++steps) {
      env->get_state(state);
      int best = 0;
      double best_q = -1e300;
      for (int a = 0; a < spec.num_actions(); ++a) {
        env->set_state(state);
        const cipg::StepResult r = env->step(a, next);
        features.compute(next, phi_next);
        const double q = r.reward + gamma * r.discount() * critic.value(phi_next);
        if (q > best_q) best_q = q, best = a;
      }
      env->set_state(state);  // note: set_state restarts the episode's step counter
      const cipg::StepResult r = env->step(best, obs);
      done = r.terminated || steps + 1 >= spec.max_episode_steps;
    }
    std::printf("episode %d: %d steps\n", episode, steps);
    total += steps;
  }
  std::printf("lookahead agent: %.1f steps on average (the random agent: about 22)\n", total / 5);
  return 0;
}
