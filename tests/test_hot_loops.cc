// Hot loops allocate nothing once warm: every critic update, a whole training iteration of each
// algorithm (sample, set, act, step, critic, actor), and the evaluation loop's per-step work.
#include <gtest/gtest.h>

#include "algorithms/actor_critic.h"
#include "algorithms/critic.h"
#include "envs/registry.h"
#include "tasks/task.h"
#include "tests/alloc_counter.h"
#include "tests/critic_oracles.h"

namespace cipg {
namespace {

TEST(HotLoops, CriticUpdatesDoNotAllocate) {
  if (!testing::allocation_counting_available()) GTEST_SKIP() << "allocation counting needs the plain allocator";
  const int n = 12;
  const auto s = testing::random_stream(n, 300, 0.9, 3);
  for (CriticKind kind : {CriticKind::kRlstd, CriticKind::kRc, CriticKind::kRrc, CriticKind::kFrrc, CriticKind::kTd0}) {
    auto c = make_critic(kind, n, {});
    ASSERT_TRUE(c->update(s[0].phi, s[0].reward, s[0].discount, s[0].phi_next));  // warm
    bool all_ok = true;
    const long before = testing::allocation_count();
    for (int i = 1; i < 300; ++i) all_ok &= c->update(s[i].phi, s[i].reward, s[i].discount, s[i].phi_next);
    const long allocations = testing::allocation_count() - before;
    ASSERT_TRUE(all_ok) << c->name() << ": a faulted critic returns early and would allocate nothing";
    EXPECT_EQ(allocations, 0) << c->name();
  }
}

TEST(HotLoops, TrainingIterationsDoNotAllocate) {
  if (!testing::allocation_counting_available()) GTEST_SKIP() << "allocation counting needs the plain allocator";
  for (const char* id : {"chain", "pendulum", "mountain_car"}) {
    auto env = make_environment(id);
    const std::shared_ptr<const FeatureMap> features = make_task_features(env->spec());
    for (const auto& entry : algorithm_registry()) {
      AlgorithmSetup setup = task_algorithm_setup(entry, find_task(id), env->spec(), features);
      setup.protocol.samples_per_iteration = 200;
      const auto ac = entry.make(setup);
      Rng rng = training_streams(5, *env);
      ASSERT_TRUE(ac->train_iteration(*env, *features, rng));  // warm
      const long before = testing::allocation_count();
      ASSERT_TRUE(ac->train_iteration(*env, *features, rng));
      EXPECT_EQ(testing::allocation_count() - before, 0) << id << " " << entry.name;
    }
  }
}

TEST(HotLoops, EvaluationStepsDoNotAllocate) {
  if (!testing::allocation_counting_available()) GTEST_SKIP() << "allocation counting needs the plain allocator";
  for (const char* id : {"chain", "pendulum", "mountain_car"}) {
    auto env = make_environment(id);
    auto features = make_task_features(env->spec());
    GibbsPolicy pi(features->dim(), env->spec().num_actions());
    std::vector<double> obs(env->spec().observation.dim());
    Eigen::VectorXd phi(features->dim()), probs(env->spec().num_actions());
    Rng rng(1);
    env->reset(1, obs);
    const long before = testing::allocation_count();
    for (int t = 0; t < 2000; ++t) {
      features->compute(obs, phi);
      pi.probabilities(phi, probs);
      if (env->step(GibbsPolicy::sample(probs, rng), obs).done()) env->reset(obs);
    }
    EXPECT_EQ(testing::allocation_count() - before, 0) << id;
  }
}

}  // namespace
}  // namespace cipg
