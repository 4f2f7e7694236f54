// The analytic core only (components envs and algorithms: Eigen, no engine, no GL): the RRC and
// RLSTD critics evaluate the random policy of the 20-state chain walk from i.i.d. samples.
#include <cipg/algorithms/critic.h>
#include <cipg/algorithms/features.h>
#include <cipg/envs/registry.h>

#include <Eigen/Dense>
#include <cstdio>
#include <vector>

int main() {
  auto env = cipg::make_environment("chain");
  const cipg::EnvSpec& spec = env->spec();
  // One RBF per fifth state along the chain's observation (the state index, 1 to 20), plus a constant.
  Eigen::VectorXd scale(1);
  scale << 1.0;
  cipg::RbfFeatures features({{1, 5, 10, 15, 20}}, scale, /*sigma=*/3.0, /*constant=*/true);
  const int n = features.dim();

  cipg::CriticParams params;
  cipg::GradientCorrectionCritic rrc(n, cipg::GradientCorrectionCritic::Regularization::kEveryCoordinate, params);
  cipg::RlstdCritic rlstd(n, params);

  cipg::Rng rng(11);
  std::vector<double> state(static_cast<size_t>(spec.state.dim())), obs(static_cast<size_t>(spec.observation.dim())),
      next(obs.size());
  Eigen::VectorXd phi(n), phi_next(n);
  for (int k = 0; k < 5000; ++k) {
    env->sample_state(rng, state);
    env->set_state(state);
    env->observe(obs);
    const cipg::StepResult r = env->step(rng.uniform_int(spec.num_actions()), next);
    features.compute(obs, phi);
    features.compute(next, phi_next);
    if (!rrc.update(phi, r.reward, 0.9 * r.discount(), phi_next) ||
        !rlstd.update(phi, r.reward, 0.9 * r.discount(), phi_next))
      return 1;
  }
  std::printf("state  V_rrc   V_rlstd\n");
  for (int s = 1; s <= 20; s += 4) {
    std::vector<double> o(obs.size(), 0.0);
    o[0] = s;
    features.compute(o, phi);
    std::printf("%5d  %6.3f  %6.3f\n", s, rrc.value(phi), rlstd.value(phi));
  }
  std::printf("||theta_rrc|| = %.3f, ||theta_rlstd|| = %.3f\n", rrc.theta().norm(), rlstd.theta().norm());
  return 0;
}
