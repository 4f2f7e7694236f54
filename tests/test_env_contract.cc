// The environment contract, checked on every registered (environment, backend) pair.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "envs/registry.h"

namespace cipg {
namespace {

struct EnvCase {
  std::string id, backend;
};

void PrintTo(const EnvCase& c, std::ostream* os) { *os << c.id << "/" << c.backend; }

std::vector<EnvCase> all_cases() {
  std::vector<EnvCase> cases;
  for (const auto& e : environment_registry()) cases.push_back({e.id, e.backend});
  return cases;
}

class EnvContract : public ::testing::TestWithParam<EnvCase> {
 protected:
  std::unique_ptr<Environment> make(ParamMap params = {}) {
    return make_environment(GetParam().id, GetParam().backend, params);
  }
};

std::vector<double> full_state(const Environment& env) {
  std::vector<double> s(static_cast<size_t>(env.spec().state.dim()));
  env.get_state(s);
  return s;
}

void expect_in_box(const SpaceSpec& box, const std::vector<double>& v) {
  ASSERT_EQ(static_cast<int>(v.size()), box.dim());
  for (int i = 0; i < box.dim(); ++i) {
    EXPECT_TRUE(std::isfinite(v[i])) << box.names[i];
    EXPECT_GE(v[i], box.low[i]) << box.names[i];
    EXPECT_LE(v[i], box.high[i]) << box.names[i];
  }
}

TEST_P(EnvContract, SpecIsConsistent) {
  auto env = make();
  const EnvSpec& s = env->spec();
  EXPECT_EQ(s.id, GetParam().id);
  EXPECT_EQ(s.backend, GetParam().backend);
  EXPECT_GE(s.num_actions(), 2);
  EXPECT_GE(s.observation.dim(), 1);  // an observation may embed the state (the acrobot's cos/sin)
  EXPECT_GT(s.max_episode_steps, 0);
  for (int i = 0; i < s.observation.dim(); ++i) EXPECT_LT(s.observation.low[i], s.observation.high[i]);
}

TEST_P(EnvContract, ResetIsDeterministicPerSeed) {
  auto a = make(), b = make();
  const int d = a->spec().observation.dim();
  std::vector<double> oa(d), ob(d);
  a->reset(42, oa);
  b->reset(42, ob);
  EXPECT_EQ(oa, ob);
  EXPECT_EQ(full_state(*a), full_state(*b));
  Rng actions(7);
  for (int t = 0; t < 200; ++t) {
    const int act = actions.uniform_int(a->spec().num_actions());
    const StepResult ra = a->step(act, oa), rb = b->step(act, ob);
    ASSERT_EQ(oa, ob) << "step " << t;
    ASSERT_EQ(ra.reward, rb.reward);
    ASSERT_EQ(ra.terminated, rb.terminated);
    if (ra.done()) {
      a->reset(oa);
      b->reset(ob);
    }
  }
  // a different seed gives a different start somewhere in a few resets
  bool differs = false;
  for (uint64_t seed = 1; seed < 6 && !differs; ++seed) {
    a->reset(seed, oa);
    b->reset(seed + 100, ob);
    differs = oa != ob;
  }
  EXPECT_TRUE(differs);
}

TEST_P(EnvContract, ObservationsStayInsideTheirSpec) {
  auto env = make();
  const EnvSpec& s = env->spec();
  std::vector<double> obs(s.observation.dim());
  Rng actions(3);
  env->reset(1, obs);
  expect_in_box(s.observation, obs);
  for (int t = 0; t < 5000; ++t) {
    const StepResult r = env->step(actions.uniform_int(s.num_actions()), obs);
    expect_in_box(s.observation, obs);
    if (::testing::Test::HasFailure()) FAIL() << "step " << t;
    if (r.done()) env->reset(obs);
  }
}

TEST_P(EnvContract, SetStateRoundTripsAndStepIsReproducible) {
  auto env = make();
  const EnvSpec& s = env->spec();
  Rng sampler(11);
  std::vector<double> state(s.state.dim()), obs1(s.observation.dim()), obs2(s.observation.dim());
  for (int i = 0; i < 100; ++i) {
    env->sample_state(sampler, state);
    env->set_state(state);
    EXPECT_EQ(full_state(*env), state);
    EXPECT_EQ(env->elapsed_steps(), 0);
    const int a = i % s.num_actions();
    env->seed(1000 + i);
    const StepResult r1 = env->step(a, obs1);
    env->set_state(state);
    env->seed(1000 + i);
    const StepResult r2 = env->step(a, obs2);
    EXPECT_EQ(obs1, obs2);
    EXPECT_EQ(r1.reward, r2.reward);
    EXPECT_EQ(r1.terminated, r2.terminated);
  }
}

TEST_P(EnvContract, SetStateRejectsInvalidStates) {
  auto env = make();
  const EnvSpec& s = env->spec();
  std::vector<double> state(s.state.dim());
  Rng sampler(5);
  env->sample_state(sampler, state);
  std::vector<double> bad = state;
  bad[0] = std::nan("");
  EXPECT_THROW(env->set_state(bad), InputError);
  bad = state;
  bad[0] = s.state.high[0] + 1.0;
  EXPECT_THROW(env->set_state(bad), InputError);
  bad.push_back(0);
  EXPECT_THROW(env->set_state(bad), InputError);
  std::vector<double> obs(s.observation.dim());
  EXPECT_THROW(env->step(-1, obs), InputError);
  EXPECT_THROW(env->step(s.num_actions(), obs), InputError);
}

TEST_P(EnvContract, EpisodesEndAndTruncationIsNotTermination) {
  const int limit = 50;
  auto env = make({{"max_episode_steps", std::to_string(limit)}});
  const EnvSpec& s = env->spec();
  std::vector<double> obs(s.observation.dim());
  Rng actions(9);
  int terminations = 0, truncations = 0;
  for (int episode = 0; episode < 40; ++episode) {
    env->reset(static_cast<uint64_t>(episode), obs);
    int t = 0;
    StepResult r;
    do {
      r = env->step(actions.uniform_int(s.num_actions()), obs);
      ++t;
      EXPECT_FALSE(r.terminated && r.truncated);
      EXPECT_EQ(r.discount(), r.terminated ? 0.0 : 1.0);
    } while (!r.done());
    EXPECT_LE(t, limit);
    if (r.truncated) {
      EXPECT_EQ(t, limit);
      ++truncations;
    } else {
      ++terminations;
    }
    EXPECT_EQ(env->elapsed_steps(), t);
  }
  EXPECT_EQ(terminations + truncations, 40);
}

TEST_P(EnvContract, SampledTrainingStatesAreValid) {
  auto env = make();
  std::vector<double> state(env->spec().state.dim());
  Rng sampler(21);
  for (int i = 0; i < 1000; ++i) {
    env->sample_state(sampler, state);
    EXPECT_NO_THROW(env->set_state(state));
  }
}

TEST_P(EnvContract, DescribesSomethingToDraw) {
  auto env = make();
  std::vector<double> obs(env->spec().observation.dim());
  env->reset(0, obs);
  Scene scene;
  env->describe(scene);
  EXPECT_FALSE(scene.primitives.empty());
  EXPECT_LT(scene.view_min.x, scene.view_max.x);
  EXPECT_LT(scene.view_min.y, scene.view_max.y);
}

INSTANTIATE_TEST_SUITE_P(AllEnvironments, EnvContract, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<EnvCase>& param_info) {
                           return param_info.param.id + "_" + param_info.param.backend;
                         });

TEST(Registry, UnknownNamesListTheValidChoices) {
  try {
    make_environment("pong", "analytic");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("valid environments: chain, pendulum, mountain_car, gym_mountain_car, cartpole, acrobot"), std::string::npos);
  }
  try {
    make_environment("chain", "bullet");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no backend 'bullet'; valid backends: analytic"), std::string::npos);
  }
  EXPECT_THROW(make_environment("chain", "analytic", {{"gamma", "0.5"}}), InputError);
}

}  // namespace
}  // namespace cipg
