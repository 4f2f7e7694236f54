#include <gtest/gtest.h>

#include <cmath>

#include "algorithms/features.h"
#include "envs/registry.h"
#include "tasks/task.h"

namespace cipg {
namespace {

// The factorised grid evaluation equals the direct formula exp(-||z - c||^2 / (2 sigma^2)): exp(a) exp(b)
// and exp(a + b) differ by about |a + b| eps relatively, and |a + b| reaches ~20 far from a centre.
// Measured worst relative difference 2.3e-15 over 200 training states per environment; bound 2e-14.
TEST(Features, MatchTheDirectRbfFormulaWithThePapersShapes) {
  struct Case {
    const char* env;
    int n;
    double sigma;
    std::vector<double> scale;
  };
  for (const Case& c : {Case{"chain", 12, 4.0, {1.0}}, Case{"pendulum", 10, 0.5, {std::acos(-1.0) / 2, 2.0}},
                        Case{"mountain_car", 13, 0.5, {1.0, 0.07}}}) {
    auto env = make_environment(c.env);
    auto f = make_task_features(env->spec());
    ASSERT_EQ(f->dim(), c.n) << c.env;
    const Eigen::MatrixXd centers = dynamic_cast<const RbfFeatures&>(*f).centers();
    ASSERT_EQ(centers.rows(), c.n - 1);
    Rng rng(7);
    std::vector<double> state(env->spec().state.dim()), obs(env->spec().observation.dim());
    Eigen::VectorXd phi(c.n);
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
      env->sample_state(rng, state);
      env->set_state(state);
      env->observe(obs);
      f->compute(obs, phi);
      EXPECT_EQ(phi(0), 1.0);
      for (int k = 0; k < centers.rows(); ++k) {
        double d2 = 0;
        for (int i = 0; i < centers.cols(); ++i) {
          const double z = obs[i] / c.scale[i] - centers(k, i);
          d2 += z * z;
        }
        const double direct = std::exp(-d2 / (2 * c.sigma * c.sigma));
        worst = std::max(worst, std::fabs(phi(k + 1) - direct) / direct);
      }
    }
    EXPECT_LT(worst, 2e-14) << c.env;
  }
}

TEST(Features, GridOrderIsTheLastComponentFastest) {
  auto env = make_environment("mountain_car");
  const Eigen::MatrixXd c = dynamic_cast<const RbfFeatures&>(*make_task_features(env->spec())).centers();
  EXPECT_EQ(c(0, 0), -1.1);
  EXPECT_EQ(c(0, 1), -0.7);
  EXPECT_EQ(c(1, 1), 0.0);
  EXPECT_EQ(c(3, 0), -0.6);
  EXPECT_EQ(c(11, 0), 0.4);
  EXPECT_EQ(c(11, 1), 0.7);
}

// The car's position normalised to [-1, 1] as the paper says (car_position_offset = -0.35,
// car_position_scale = 0.85): every feature equals the direct formula on z = ((x + 0.35) / 0.85,
// v / 0.07) with the paper's centres. The offset is folded into the centres (c + offset / scale),
// which rounds once more than the direct z; measured worst relative difference 6.2e-15 over 200
// training states, bound 2e-14 as above.
TEST(Features, AnOffsetNormalisesThePositionBeforeTheCentres) {
  auto env = make_environment("mountain_car");
  FeatureLayout layout = find_task("mountain_car").features;
  ASSERT_EQ(layout.axes[0].offset_param, "car_position_offset");
  layout.axes[0].offset = -0.35;
  layout.axes[0].scale = 0.85;
  auto f = make_feature_map(layout, env->spec());
  const double paper_x[] = {-1.1, -0.6, -0.1, 0.4}, paper_v[] = {-0.7, 0.0, 0.7};
  Rng rng(11);
  std::vector<double> state(env->spec().state.dim()), obs(env->spec().observation.dim());
  Eigen::VectorXd phi(f->dim());
  ASSERT_EQ(f->dim(), 13);
  double worst = 0, lowest_z = 1, highest_z = -1;
  for (int trial = 0; trial < 200; ++trial) {
    env->sample_state(rng, state);
    env->set_state(state);
    env->observe(obs);
    f->compute(obs, phi);
    const double zx = (obs[0] + 0.35) / 0.85, zv = obs[1] / 0.07;
    lowest_z = std::min(lowest_z, zx);
    highest_z = std::max(highest_z, zx);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) {
        const double d2 = (zx - paper_x[i]) * (zx - paper_x[i]) + (zv - paper_v[j]) * (zv - paper_v[j]);
        const double direct = std::exp(-d2 / (2 * 0.5 * 0.5));
        worst = std::max(worst, std::fabs(phi(1 + 3 * i + j) - direct) / direct);
      }
  }
  EXPECT_LT(worst, 2e-14);
  EXPECT_GE(lowest_z, -1.0);  // the training states' positions map into [-1, 1]
  EXPECT_LT(highest_z, 1.0);
  EXPECT_LT(lowest_z, -0.9);
  EXPECT_GT(highest_z, 0.9);
}

}  // namespace
}  // namespace cipg
