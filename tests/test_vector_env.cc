// The batch engine's vector environment (envs/vector_env.h) against N scalar environments stepped
// by hand with Gymnasium's autoreset rules, for every registered (environment, backend) pair: bit
// for bit where the lanes are scalar environments or an engine's shared worlds, to a few ulp where
// they are a SIMD kernel; the same on 1 and 2 threads. And the Box2D car's shared worlds lane by
// lane against the scalar Box2D car, compaction and lanes left out of a step included.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/error.h"
#include "envs/batch_env.h"
#include "envs/registry.h"
#include "envs/vector_env.h"

namespace cipg {
namespace {

constexpr int kEnvs = 5;
constexpr int kSteps = 60;

// What N scalar environments give under Gymnasium's autoreset rule `mode`: per step, the
// observations (N x d), rewards and flags, and (same-step mode) the final observations.
struct Expected {
  std::vector<std::vector<double>> obs, final_obs;
  std::vector<std::vector<double>> rewards;
  std::vector<std::vector<uint8_t>> terminated, truncated, ended;
};

Expected scalar_reference(const std::string& id, const std::string& backend, const ParamMap& params,
                          const std::vector<std::vector<int64_t>>& actions, AutoresetMode mode) {
  std::vector<std::unique_ptr<Environment>> envs;
  const int d = find_environment(id, backend).make(params)->spec().observation.dim();
  std::vector<double> o(static_cast<size_t>(d));
  Expected e;
  std::vector<double> first;
  for (int i = 0; i < kEnvs; ++i) {
    envs.push_back(make_environment(id, backend, params));
    envs.back()->reset(100 + static_cast<uint64_t>(i), o);
    first.insert(first.end(), o.begin(), o.end());
  }
  e.obs.push_back(first);
  std::vector<bool> pending(kEnvs, false);
  for (const auto& a : actions) {
    std::vector<double> obs, fin(static_cast<size_t>(kEnvs * d), 0.0), rew(kEnvs, 0.0);
    std::vector<uint8_t> term(kEnvs, 0), trunc(kEnvs, 0), ended(kEnvs, 0);
    for (int i = 0; i < kEnvs; ++i) {
      Environment& env = *envs[static_cast<size_t>(i)];
      if (mode == AutoresetMode::kNextStep && pending[static_cast<size_t>(i)]) {
        env.reset(o);
        pending[static_cast<size_t>(i)] = false;
      } else {
        const StepResult r = env.step(static_cast<int>(a[static_cast<size_t>(i)]), o);
        rew[static_cast<size_t>(i)] = r.reward;
        term[static_cast<size_t>(i)] = r.terminated;
        trunc[static_cast<size_t>(i)] = r.truncated;
        if (r.done()) {
          if (mode == AutoresetMode::kNextStep) {
            pending[static_cast<size_t>(i)] = true;
          } else {
            ended[static_cast<size_t>(i)] = 1;
            std::copy(o.begin(), o.end(), fin.begin() + i * d);
            env.reset(o);
          }
        }
      }
      obs.insert(obs.end(), o.begin(), o.end());
    }
    e.obs.push_back(obs);
    e.final_obs.push_back(fin);
    e.rewards.push_back(rew);
    e.terminated.push_back(term);
    e.truncated.push_back(trunc);
    e.ended.push_back(ended);
  }
  return e;
}

// |a - b| within `tolerance` of the larger magnitude (and of 1 near zero); exact when tolerance = 0.
double worst_simd_deviation = 0;  // the largest relative difference a SIMD lane showed

bool close(double a, double b, double tolerance) {
  if (tolerance == 0) return a == b || (std::isnan(a) && std::isnan(b));
  const double relative = std::fabs(a - b) / std::max({1.0, std::fabs(a), std::fabs(b)});
  worst_simd_deviation = std::max(worst_simd_deviation, relative);
  return relative <= tolerance;
}

// A SIMD kernel agrees with its scalar model to 1-3 ulp per step (test_batch_envs.cc); over these
// episodes of at most 17 steps the largest relative difference measured is 6.9e-16 (printed below),
// and the tolerance is about 10x that. Flags and rewards must agree exactly.
constexpr double kSimdTolerance = 1e-14;

TEST(VectorEnvironment, EqualsScalarEnvironmentsUnderGymnasiumsAutoresetForEveryPair) {
  int simd = 0, engine = 0, scalar = 0;
  for (const EnvironmentEntry& entry : environment_registry()) {
    ParamMap params;
    for (const ParamSpec& p : entry.params())
      if (p.name == "max_episode_steps") params["max_episode_steps"] = "17";  // every lane ends several times
    const int m = entry.make(params)->spec().num_actions();
    Rng draw(8);
    std::vector<std::vector<int64_t>> actions(kSteps, std::vector<int64_t>(kEnvs));
    for (auto& a : actions)
      for (auto& x : a) x = static_cast<int64_t>(draw.uniform_int(m));
    for (const AutoresetMode mode : {AutoresetMode::kNextStep, AutoresetMode::kSameStep}) {
      const Expected e = scalar_reference(entry.id, entry.backend, params, actions, mode);
      for (const bool registered : {true, false}) {
        for (const int threads : {1, 2}) {
          VectorOptions options;
          options.threads = threads;
          options.autoreset = mode;
          options.registered_batch = registered;
          auto v = make_vector_environment(entry.id, entry.backend, params, kEnvs, options);
          const std::string where = entry.id + " (" + entry.backend + ") " + std::string(v->kind()) + " threads " +
                                    std::to_string(threads) + (mode == AutoresetMode::kNextStep ? " next" : " same");
          const double tolerance = v->kind() == "simd" ? kSimdTolerance : 0;
          if (!registered) {
            EXPECT_EQ(v->kind(), "scalar") << where;
          }
          if (threads == 1 && mode == AutoresetMode::kNextStep) {
            simd += v->kind() == "simd";
            engine += v->kind() == "engine";
            scalar += v->kind() == "scalar";
          }
          std::vector<std::optional<uint64_t>> seeds;
          for (int i = 0; i < kEnvs; ++i) seeds.emplace_back(100 + i);
          v->reset(seeds);
          const int d = v->obs_dim();
          for (int k = 0; k < kEnvs * d; ++k) ASSERT_TRUE(close(v->observations()[k], e.obs[0][static_cast<size_t>(k)], tolerance)) << where;
          for (int t = 0; t < kSteps; ++t) {
            v->step(actions[static_cast<size_t>(t)]);
            const auto u = static_cast<size_t>(t);
            for (int i = 0; i < kEnvs; ++i) {
              const auto k = static_cast<size_t>(i);
              ASSERT_EQ(v->rewards()[i], e.rewards[u][k]) << where << " step " << t << " env " << i;
              ASSERT_EQ(v->terminated()[i], e.terminated[u][k]) << where << " step " << t << " env " << i;
              ASSERT_EQ(v->truncated()[i], e.truncated[u][k]) << where << " step " << t << " env " << i;
              if (mode == AutoresetMode::kSameStep) {
                ASSERT_EQ(v->ended()[i], e.ended[u][k]) << where;
              }
              for (int c = 0; c < d; ++c) {
                const size_t at = k * static_cast<size_t>(d) + static_cast<size_t>(c);
                ASSERT_TRUE(close(v->observations()[at], e.obs[u + 1][at], tolerance))
                    << where << " step " << t << " env " << i << ": " << v->observations()[at] << " vs "
                    << e.obs[u + 1][at];
                if (mode == AutoresetMode::kSameStep && e.ended[u][k]) {
                  ASSERT_TRUE(close(v->final_observations()[at], e.final_obs[u][at], tolerance)) << where;
                }
              }
            }
          }
        }
      }
    }
  }
  std::printf("[ vector ] largest relative difference of a SIMD lane from its scalar environment: %.3g\n",
              worst_simd_deviation);
  // the three kinds of batch are all exercised: the analytic SIMD kernels, the Box2D worlds, the rest
  EXPECT_GE(simd, 3);
  EXPECT_GE(engine, 1);
  EXPECT_GE(scalar, 4);
}

TEST(VectorEnvironment, ResetsByMaskAndRejectsBadInput) {
  auto v = make_vector_environment("cartpole", "analytic", {}, 3);
  v->reset({});
  std::vector<double> before(12), after(12);
  std::copy(v->observations(), v->observations() + 12, before.begin());
  // only environment 1 is reset, with seed 7: the others keep their observations
  const std::vector<std::optional<uint64_t>> seeds{std::nullopt, 7, std::nullopt};
  v->reset(seeds, std::vector<uint8_t>{0, 1, 0});
  std::copy(v->observations(), v->observations() + 12, after.begin());
  auto single = make_environment("cartpole", "analytic");
  std::vector<double> o(4);
  single->reset(7, o);
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(after[static_cast<size_t>(c)], before[static_cast<size_t>(c)]);
    EXPECT_EQ(after[static_cast<size_t>(8 + c)], before[static_cast<size_t>(8 + c)]);
    EXPECT_EQ(after[static_cast<size_t>(4 + c)], o[static_cast<size_t>(c)]);  // the same start draws
  }
  EXPECT_THROW(v->step(std::vector<int64_t>{0, 2, 0}), InputError);     // out of range
  EXPECT_THROW(v->step(std::vector<int64_t>{0, 1}), InputError);        // one short
  EXPECT_THROW(v->reset(std::vector<std::optional<uint64_t>>(2)), InputError);  // two seeds for three
  EXPECT_THROW(make_vector_environment("cartpole", "analytic", {}, 0), InputError);
}

// The Box2D batch's cars share worlds of 64 (here three, the last one partial): each lane follows
// the scalar Box2D car bit for bit, also after lanes change places, while others sit out steps
// (they are placed again from their state before they next move) and after restarts.
TEST(Box2DBatch, EveryLaneIsTheScalarCarBitForBit) {
  constexpr int kLanes = 130;
  const ParamMap params{{"start_low", "-1.1"}, {"start_high", "0.3"}};  // starts far apart, some near the wall
  auto batch = make_batch_environment("mountain_car", "box2d", params, kLanes);
  ASSERT_EQ(batch->kind(), "engine");
  std::vector<std::unique_ptr<Environment>> cars;
  std::vector<double> obs(2), a(2), b(2);
  for (int i = 0; i < kLanes; ++i) {
    cars.push_back(make_environment("mountain_car", "box2d", params));
    cars.back()->reset(derive_seed(3, static_cast<uint64_t>(i)), obs);
    batch->reset_lane(i, derive_seed(3, static_cast<uint64_t>(i)));
  }
  Rng draw(5);
  std::vector<int> actions(kLanes);
  int count = kLanes, at_wall = 0;
  for (int step = 0; step < 150; ++step) {
    for (auto& x : actions) x = static_cast<int>(draw.uniform_int(3));
    batch->step(count, actions);
    for (int i = 0; i < count; ++i) {
      const StepResult r = cars[static_cast<size_t>(i)]->step(actions[static_cast<size_t>(i)], obs);
      cars[static_cast<size_t>(i)]->get_state(a);
      batch->get_lane_state(i, b);
      ASSERT_EQ(a, b) << "lane " << i << " step " << step;
      ASSERT_EQ(r.terminated, batch->terminated(i));
      ASSERT_EQ(r.reward, batch->reward(i));
      at_wall += b[0] == -1.2;
    }
    if (step == 40) {  // compaction: 30 lanes leave the front, the rest sit out 20 steps
      for (int i = 0; i < 30; ++i) {
        batch->swap_lanes(i, kLanes - 1 - i);
        std::swap(cars[static_cast<size_t>(i)], cars[static_cast<size_t>(kLanes - 1 - i)]);
      }
      count = kLanes - 30;
    }
    if (step == 60) {  // the lanes that sat out move again: as if placed in their state by set_state
      for (int i = count; i < kLanes; ++i) {
        batch->get_lane_state(i, b);
        cars[static_cast<size_t>(i)]->set_state(b);
      }
      count = kLanes;
    }
    if (step == 100)  // restarts from the continuing streams, as Environment::reset() does
      for (int i = 0; i < kLanes; i += 3) {
        batch->restart_lane(i);
        cars[static_cast<size_t>(i)]->reset(obs);
      }
  }
  EXPECT_GT(at_wall, 0);  // cars were stopped by the shared wall (and some placed against it at step 60)
}

}  // namespace
}  // namespace cipg
