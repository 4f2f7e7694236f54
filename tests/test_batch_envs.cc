// The batched environments against their scalar models: one step from the same state and noise
// stream agrees to a few ulp (Highway's sin/cos against libm's), on every instruction set the
// kernels were compiled for; lanes do not depend on the batch size; the scalar fallback batch is
// its scalar environments bit for bit.

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "envs/batch_env.h"
#include "envs/registry.h"

namespace cipg {
namespace {

// Distance in units in the last place between two finite doubles (0 when equal, +-0 equal).
double ulp_distance(double a, double b) {
  if (a == b) return 0;
  auto ordered = [](double x) {
    const auto bits = std::bit_cast<int64_t>(x);
    return bits < 0 ? std::numeric_limits<int64_t>::min() - bits : bits;
  };
  return std::fabs(static_cast<double>(ordered(a) - ordered(b)));
}

// One step of lane (trial mod capacity) of a batch against the scalar model, over `trials` states
// drawn from the training distribution and random actions. A difference is measured in ulp of the
// component's scale (its largest magnitude over the trials): a result that cancels to nearly zero
// (a velocity reversing) carries the rounding of its large terms, which is no larger than that.
struct StepAgreement {
  double max_ulp = 0;      // max over components of max |batch - scalar| / ulp(scale)
  double max_ulp_raw = 0;  // in ulp of the result itself
  int identical = 0;       // trials whose whole state matched bit for bit
  int trials = 0;
};

StepAgreement one_step_agreement(const std::string& id, int trials, int capacity, const ParamMap& params = {}) {
  auto scalar = make_environment(id, "analytic", params);
  auto batch = make_batch_environment(id, "analytic", params, capacity);
  const int n = scalar->spec().state.dim();
  const int m = scalar->spec().num_actions();
  std::vector<double> state(static_cast<size_t>(n)), a(static_cast<size_t>(n)), b(static_cast<size_t>(n)),
      obs(static_cast<size_t>(scalar->spec().observation.dim())), scale(static_cast<size_t>(n)),
      worst(static_cast<size_t>(n));
  std::vector<int> actions(static_cast<size_t>(capacity));
  Rng draw(2024);
  StepAgreement agreement;
  agreement.trials = trials;
  for (int t = 0; t < trials; t += capacity) {
    const int count = std::min(capacity, trials - t);
    std::vector<std::vector<double>> expected(static_cast<size_t>(count));
    for (int i = 0; i < count; ++i) {
      const uint64_t seed = derive_seed(7, static_cast<uint64_t>(t + i));
      scalar->sample_state(draw, state);
      const int action = draw.uniform_int(m);
      actions[static_cast<size_t>(i)] = action;
      scalar->reset(seed, obs);
      scalar->set_state(state);
      scalar->step(action, obs);
      scalar->get_state(a);
      expected[static_cast<size_t>(i)] = a;
      batch->reset_lane(i, seed);  // the same noise stream
      batch->set_lane_state(i, state);
    }
    batch->step(count, actions);
    for (int i = 0; i < count; ++i) {
      batch->get_lane_state(i, b);
      const auto& e = expected[static_cast<size_t>(i)];
      bool same = true;
      for (size_t k = 0; k < static_cast<size_t>(n); ++k) {
        same = same && std::bit_cast<uint64_t>(e[k]) == std::bit_cast<uint64_t>(b[k]);
        scale[k] = std::max(scale[k], std::fabs(e[k]));
        worst[k] = std::max(worst[k], std::fabs(e[k] - b[k]));
        agreement.max_ulp_raw = std::max(agreement.max_ulp_raw, ulp_distance(e[k], b[k]));
      }
      agreement.identical += same ? 1 : 0;
    }
  }
  for (size_t k = 0; k < static_cast<size_t>(n); ++k)
    if (scale[k] > 0)
      agreement.max_ulp = std::max(agreement.max_ulp, worst[k] / (std::nextafter(scale[k], INFINITY) - scale[k]));
  return agreement;
}

// The measured bounds (10^5 steps each, in ulp of the component's scale; docs/determinism.md) are
// 1 ulp for the car and the cart-pole on every target, and for the pendulum (16 sin/cos per step:
// RK4, two substeps) 2 ulp on AVX2/AVX-512 and 3 on SSE4/SSSE3; the tolerances are about 4x that.
TEST(BatchEnvironment, OneStepAgreesWithTheScalarModelToAFewUlpOnEveryInstructionSet) {
  const struct {
    const char* id;
    double tolerance;
  } cases[] = {{"mountain_car", 4}, {"pendulum", 12}, {"cartpole", 4}};
  for (const int64_t target : hwy::SupportedAndGeneratedTargets()) {
    hwy::SetSupportedTargetsForTest(target);
    ASSERT_EQ(std::string(batch_simd_target()), hwy::TargetName(target));
    for (const auto& c : cases) {
      const StepAgreement s = one_step_agreement(c.id, 100000, 64);
      std::printf("%-12s %-6s max %.2f ulp of the scale, %.0f ulp of the result, %d/%d bit-identical\n", c.id,
                  hwy::TargetName(target), s.max_ulp, s.max_ulp_raw, s.identical, s.trials);
      EXPECT_LE(s.max_ulp, c.tolerance) << c.id << " on " << hwy::TargetName(target);
      EXPECT_GT(s.identical, s.trials / 2) << c.id << ": most steps should match the scalar model exactly";
    }
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(BatchEnvironment, WideTargetsGiveTheSameBits) {
  // AVX2 and AVX-512 both have fused multiply-add and Highway evaluates the same polynomials, so a
  // binary gives the same results on either (the pinned reproduction relies on it)
  const auto targets = hwy::SupportedAndGeneratedTargets();
  std::vector<int64_t> wide;
  for (int64_t t : targets)
    if (t == HWY_AVX2 || t == HWY_AVX3) wide.push_back(t);
  if (wide.size() < 2) GTEST_SKIP() << "needs a CPU with both AVX2 and AVX-512";
  std::vector<std::vector<double>> result;
  for (int64_t t : wide) {
    hwy::SetSupportedTargetsForTest(t);
    for (const char* id : {"mountain_car", "pendulum", "cartpole"}) {
      auto batch = make_batch_environment(id, "analytic", {}, 100);
      std::vector<int> actions(100);
      std::vector<double> all, s(static_cast<size_t>(batch->spec().state.dim()));
      for (int i = 0; i < 100; ++i) batch->reset_lane(i, derive_seed(3, static_cast<uint64_t>(i)));
      for (int step = 0; step < 50; ++step) {
        for (int i = 0; i < 100; ++i) actions[static_cast<size_t>(i)] = (i + step) % batch->spec().num_actions();
        batch->step(100, actions);
      }
      for (int i = 0; i < 100; ++i) {
        batch->get_lane_state(i, s);
        all.insert(all.end(), s.begin(), s.end());
      }
      result.push_back(all);
    }
  }
  hwy::SetSupportedTargetsForTest(0);
  for (size_t k = 0; k < 3; ++k)
    EXPECT_TRUE(std::equal(result[k].begin(), result[k].end(), result[k + 3].begin(), [](double x, double y) {
      return std::bit_cast<uint64_t>(x) == std::bit_cast<uint64_t>(y);
    })) << "case " << k;
}

// Lane i of a batch of any capacity follows the same trajectory, bit for bit.
TEST(BatchEnvironment, ALaneDoesNotDependOnTheBatchSizeOrItsIndex) {
  for (const char* id : {"mountain_car", "pendulum", "cartpole", "chain", "acrobot"}) {
    std::vector<std::vector<double>> final_states;
    for (int capacity : {1, 3, 17, 64}) {
      auto batch = make_batch_environment(id, "analytic", {}, capacity);
      const int n = batch->spec().state.dim();
      // episode 0 runs in the last lane; the other lanes run other episodes
      for (int i = 0; i < capacity; ++i) batch->reset_lane(i, derive_seed(11, static_cast<uint64_t>(capacity - 1 - i)));
      std::vector<int> actions(static_cast<size_t>(capacity));
      for (int step = 0; step < 40; ++step) {
        for (int i = 0; i < capacity; ++i) actions[static_cast<size_t>(i)] = (step * 7 + (i == capacity - 1 ? 0 : i)) % batch->spec().num_actions();
        batch->step(capacity, actions);
      }
      std::vector<double> s(static_cast<size_t>(n));
      batch->get_lane_state(capacity - 1, s);
      final_states.push_back(s);
    }
    for (size_t k = 1; k < final_states.size(); ++k)
      for (size_t c = 0; c < final_states[0].size(); ++c)
        EXPECT_EQ(std::bit_cast<uint64_t>(final_states[0][c]), std::bit_cast<uint64_t>(final_states[k][c]))
            << id << " capacity case " << k << " component " << c;
  }
}

// The fallback batch is its scalar environments: the same seeds and actions give the same bits,
// the same rewards and the same terminated/truncated flags; swapping lanes carries everything.
TEST(BatchEnvironment, TheScalarFallbackMatchesItsScalarEnvironmentsExactly) {
  for (const char* id : {"chain", "acrobot"}) {
    const ParamMap params{{"max_episode_steps", "30"}};
    auto batch = make_batch_environment(id, "analytic", params, 5);
    std::vector<std::unique_ptr<Environment>> scalar;
    const int n = batch->spec().state.dim();
    std::vector<double> obs(static_cast<size_t>(batch->spec().observation.dim())), a(static_cast<size_t>(n)),
        b(static_cast<size_t>(n));
    for (int i = 0; i < 5; ++i) {
      scalar.push_back(make_environment(id, "analytic", params));
      scalar.back()->reset(derive_seed(5, static_cast<uint64_t>(i)), obs);
      batch->reset_lane(i, derive_seed(5, static_cast<uint64_t>(i)));
    }
    batch->swap_lanes(1, 3);
    std::swap(scalar[1], scalar[3]);
    std::vector<int> actions(5);
    for (int step = 0; step < 30; ++step) {
      for (int i = 0; i < 5; ++i) actions[static_cast<size_t>(i)] = (step + i) % batch->spec().num_actions();
      batch->step(5, actions);
      for (int i = 0; i < 5; ++i) {
        const StepResult r = scalar[static_cast<size_t>(i)]->step(actions[static_cast<size_t>(i)], obs);
        EXPECT_EQ(r.reward, batch->reward(i));
        EXPECT_EQ(r.terminated, batch->terminated(i));
        EXPECT_EQ(r.truncated, batch->truncated(i)) << id << " step " << step;
        for (size_t c = 0; c < obs.size(); ++c) EXPECT_EQ(obs[c], batch->observation(static_cast<int>(c))[i]);
        scalar[static_cast<size_t>(i)]->get_state(a);
        batch->get_lane_state(i, b);
        EXPECT_EQ(a, b);
      }
    }
  }
}

TEST(BatchEnvironment, TruncatesAtTheStepLimitAndRejectsBadInput) {
  auto batch = make_batch_environment("pendulum", "analytic", {{"max_episode_steps", "3"}, {"noise_amplitude", "0"}}, 2);
  for (int i = 0; i < 2; ++i) batch->reset_lane(i, static_cast<uint64_t>(i));
  const std::vector<int> none{1, 1};
  for (int step = 1; step <= 3; ++step) {
    batch->step(2, none);
    EXPECT_EQ(batch->elapsed_steps(0), step);
    EXPECT_EQ(batch->truncated(0), step == 3);  // a near-upright start does not fail in 0.3 s
    EXPECT_FALSE(batch->terminated(0));
  }
  EXPECT_THROW(batch->step(2, std::vector<int>{1, 3}), InputError);  // action out of range
  EXPECT_THROW(batch->step(3, std::vector<int>{1, 1, 1}), InputError);  // more lanes than the capacity
  EXPECT_THROW(batch->set_lane_state(0, std::vector<double>{2.0, 0, 0, 0}), InputError);  // beyond the failure angle
  EXPECT_THROW(make_batch_environment("pendulum", "analytic", {}, 0), InputError);
  EXPECT_THROW(make_batch_environment("no_such_env", "analytic", {}, 4), InputError);
}

}  // namespace
}  // namespace cipg
