#pragma once
// N environments of one (id, backend) pair stepped together with Gymnasium's autoreset rules: the
// engine behind Python's cipg.VectorEnv, for C++ callers too (EnvPool-style stepping).
//
// It drives the pair's batch (envs/batch_env.h: the problem's SIMD kernel where it registers one,
// an engine's shared worlds, or one scalar environment per lane on threads) and keeps the outputs
// Gymnasium's vector API returns: observations (N x d, row-major), rewards, terminated and
// truncated flags, and in same-step mode the final observations of the environments that ended.
// Environment i has its own RNG stream, so results do not depend on the number of threads; reset
// with seed s draws what a scalar environment reset with s draws, and an autoreset continues the
// stream as Environment::reset() does.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "core/params.h"
#include "envs/batch_env.h"

namespace cipg {

/// Gymnasium 1.x's two autoreset modes of a vector environment.
enum class AutoresetMode {
  kNextStep,  ///< an ended environment is reset by the next step() call (its action is ignored)
  kSameStep,  ///< an ended environment is reset in the same step; its last observation is kept aside
};

/// How a vector environment is built (none of it changes which numbers an environment draws).
struct VectorOptions {
  int threads = 1;  ///< threads for pairs stepped as scalar environments or engine worlds
  AutoresetMode autoreset = AutoresetMode::kNextStep;
  /// Use the pair's registered batch where it has one (a SIMD kernel agrees with the scalar model to
  /// a few ulp per step, docs/determinism.md); false steps one scalar environment per lane, bit for
  /// bit the scalar environments.
  bool registered_batch = true;
};

/// N environments with autoreset over one batch (see the file comment).
class VectorEnvironment {
 public:
  /// Drives `batch` (all of its capacity() lanes) with autoreset `mode`.
  VectorEnvironment(std::unique_ptr<BatchEnvironment> batch, AutoresetMode mode);

  /// Resets the environments flagged by `mask` (every one when `mask` is empty): environment i is
  /// reseeded with seeds[i] when it has a value, else continues its stream. `seeds` is empty
  /// (continue all) or has one entry per environment; throws InputError on other sizes.
  void reset(std::span<const std::optional<uint64_t>> seeds = {}, std::span<const uint8_t> mask = {});
  /// Steps every environment with actions[i] (N values) and applies the autoreset rule; an
  /// environment reset by this call (next-step mode) ignores its action. Throws InputError on a
  /// wrong count or an action outside [0, num_actions) of an environment that is stepped.
  void step(std::span<const int64_t> actions);

  /// Number of environments N.
  int size() const { return batch_->capacity(); }
  /// Observation dimension d.
  int obs_dim() const { return obs_dim_; }
  /// Static description of every environment.
  const EnvSpec& spec() const { return batch_->spec(); }
  /// The autoreset mode.
  AutoresetMode mode() const { return mode_; }
  /// How the lanes are computed: "simd", "engine" or "scalar" (BatchEnvironment::kind).
  std::string_view kind() const { return batch_->kind(); }

  /// Observations (N x d, row-major): after a step, the next observations (same-step mode: the
  /// start observation of an environment that just ended).
  const double* observations() const { return obs_.data(); }
  /// Rewards (N).
  const double* rewards() const { return rewards_.data(); }
  /// Terminated flags (N, 0 or 1).
  const uint8_t* terminated() const { return terminated_.data(); }
  /// Truncated flags (N, 0 or 1).
  const uint8_t* truncated() const { return truncated_.data(); }
  /// Same-step mode: the last observation of each environment that ended in this step (N x d; rows
  /// of the others are stale), flagged by ended().
  const double* final_observations() const { return final_obs_.data(); }
  /// Same-step mode: 1 where the environment ended in this step and was reset.
  const uint8_t* ended() const { return ended_.data(); }
  /// Next-step mode: 1 where the next step() resets instead of stepping.
  const uint8_t* pending_reset() const { return pending_.data(); }
  /// Writes environment i's full state (spec().state.dim() values).
  void get_state(int i, std::span<double> state) const;
  /// The batch underneath.
  const BatchEnvironment& batch() const { return *batch_; }

 private:
  void gather(int lane, double* out) const;
  void gather_all();

  std::unique_ptr<BatchEnvironment> batch_;
  AutoresetMode mode_;
  int obs_dim_;
  std::vector<const double*> rows_;  // the batch's observation rows
  std::vector<int> actions_;
  std::vector<double> obs_, rewards_, final_obs_;
  std::vector<uint8_t> terminated_, truncated_, ended_, pending_;
};

/// N = `num_envs` environments of (id, backend) with `params` over the defaults, built like
/// make_batch_environment; throws InputError like it.
std::unique_ptr<VectorEnvironment> make_vector_environment(std::string_view id, std::string_view backend,
                                                           const ParamMap& params, int num_envs,
                                                           const VectorOptions& options = {});

}  // namespace cipg
