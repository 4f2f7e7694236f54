#pragma once
// B environments of one kind stepped together (the evaluation engine's batch).
//
// A batch holds `capacity` lanes. Lane i is one episode: its state, its step counter and its own
// RNG stream (noise and start state), reseeded by reset_lane(i, seed) exactly as
// Environment::reset(seed) reseeds a scalar environment, so lane i of a batch and a scalar
// environment reset with the same seed draw the same numbers. step(count, actions) advances lanes
// [0, count) together; lanes at or past `count` are left alone (callers compact the active
// episodes to the front with swap_lanes). step(count, actions, restart) starts a new episode in
// the lanes flagged by `restart` instead of stepping them, from their own continuing stream as
// Environment::reset() does (Gymnasium's next-step autoreset; envs/vector_env.h builds on it).
// Every lane's arithmetic is element-wise, so a lane's result does not depend on the batch size,
// on its lane index, on the other lanes or on the number of threads.
//
// Observations are a structure-of-arrays block: component c of lane i is observation(c)[i]; rows
// are padded to stride() lanes (a multiple of every SIMD width).
//
// A pair may register its own batch with its registry entry (EnvironmentEntry::make_batch): the
// analytic mountain car, pendulum and Gymnasium cart-pole register their SIMD kernels
// (envs/<problem>/<problem>_batch.cc, Google Highway with runtime dispatch; envs/simd_batch.h), and
// a user's problem can register one the same way. Every other pair (chain, acrobot, the physics
// backends) gets a batch of B scalar environments with the same interface.

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "core/params.h"
#include "envs/environment.h"

namespace cipg {

/// The batch interface (non-virtual public API over protected model hooks, like Environment).
class BatchEnvironment {
 public:
  virtual ~BatchEnvironment() = default;
  BatchEnvironment(const BatchEnvironment&) = delete;
  BatchEnvironment& operator=(const BatchEnvironment&) = delete;

  /// Static description of every lane's environment.
  const EnvSpec& spec() const { return spec_; }
  /// Number of lanes.
  int capacity() const { return capacity_; }
  /// Row length of the observation block (capacity rounded up to a multiple of 16).
  int stride() const { return stride_; }
  /// How the lanes are computed: "simd" (a SIMD kernel, a few ulp from the scalar model), "engine"
  /// (an engine's shared worlds) or "scalar" (one scalar environment per lane, bit for bit).
  virtual std::string_view kind() const = 0;

  /// Reseeds lane `lane`'s RNG with `seed`, draws a start state from it and restarts its step counter.
  void reset_lane(int lane, uint64_t seed);
  /// Sets lane `lane`'s full state after validating it like Environment::set_state (throws InputError).
  void set_lane_state(int lane, std::span<const double> state);
  /// Writes lane `lane`'s full state (spec().state.dim() values).
  virtual void get_lane_state(int lane, std::span<double> state) const = 0;

  /// Advances lanes [0, count) one control step under actions[i] (count values in [0, num_actions)).
  void step(int count, std::span<const int> actions);
  /// Like step(count, actions), except that each lane i with restart[i] != 0 (restart has count
  /// values) is not stepped but starts a new episode like restart_lane(i); its action is ignored.
  void step(int count, std::span<const int> actions, std::span<const uint8_t> restart);
  /// Draws a new start state for `lane` from its own continuing stream (no reseed, like
  /// Environment::reset()), restarts its step counter and clears its reward and flags.
  void restart_lane(int lane);
  /// Exchanges two lanes entirely (state, step counter, RNG stream).
  void swap_lanes(int a, int b);

  /// Row `component` of the observation block (stride() values; lanes >= count are stale).
  const double* observation(int component) const { return observation_row(component); }
  /// Reward of lane `lane`'s last step.
  double reward(int lane) const { return reward_[static_cast<size_t>(lane)]; }
  /// True when lane `lane`'s last step reached a terminal state.
  bool terminated(int lane) const { return terminated_[static_cast<size_t>(lane)] != 0; }
  /// True when lane `lane`'s last step hit the step limit in a non-terminal state.
  bool truncated(int lane) const { return truncated_[static_cast<size_t>(lane)] != 0; }
  /// True when lane `lane`'s last step gave a non-finite observation: it is terminated and a
  /// failure (a numerical fault, as StepResult::fault).
  bool fault(int lane) const { return fault_[static_cast<size_t>(lane)] != 0; }
  /// Steps lane `lane` has taken since its last reset or set_lane_state.
  int elapsed_steps(int lane) const { return elapsed_[static_cast<size_t>(lane)]; }
  /// Every lane's reward of its last step (capacity() values).
  const double* rewards() const { return reward_.data(); }
  /// Every lane's terminated flag of its last step (capacity() values, 0 or 1).
  const uint8_t* terminated_flags() const { return terminated_.data(); }
  /// Every lane's truncated flag of its last step (capacity() values, 0 or 1).
  const uint8_t* truncated_flags() const { return truncated_.data(); }

 protected:
  BatchEnvironment(EnvSpec spec, int capacity);

  /// Reseeds `lane`'s RNG with `seed`, draws a start state from it and writes it.
  virtual void start_lane(int lane, uint64_t seed) = 0;
  /// Draws a start state from `lane`'s continuing stream and writes it.
  virtual void continue_lane(int lane) = 0;
  /// Writes a validated state into `lane`.
  virtual void write_lane(int lane, std::span<const double> state) = 0;
  /// Advances lanes [0, count): writes reward_ and terminated_ of each (actions range-checked).
  /// Lanes with restart[i] != 0 (restart may be null) must not draw from their stream; their state
  /// may change, as the base restarts them (continue_lane) right after.
  virtual void advance(int count, std::span<const int> actions, const uint8_t* restart) = 0;
  /// Exchanges the model data of two lanes (the base swaps counters, rewards and flags).
  virtual void swap_model_lanes(int a, int b) = 0;
  /// Row `component` of the observation block.
  virtual const double* observation_row(int component) const = 0;
  /// Extra validity rule of a lane state (e.g. integrality); returns an error text or "".
  virtual std::string check_lane_state(std::span<const double> state) const;

  std::vector<double> reward_;
  std::vector<uint8_t> terminated_;

 private:
  EnvSpec spec_;
  int capacity_;
  int stride_;
  std::vector<uint8_t> truncated_;
  std::vector<uint8_t> fault_;
  std::vector<int> elapsed_;
};

/// How a batch is built (none of it changes which numbers a lane draws).
struct BatchOptions {
  int threads = 1;  ///< threads that step the lanes of a batch of scalar environments or engine worlds
  /// Use the pair's registered batch (EnvironmentEntry::make_batch) where it has one; false steps one
  /// scalar environment per lane, bit for bit the scalar environments.
  bool registered = true;
};

/// Builds a batch of `capacity` lanes of environment `id` on `backend` with `params` over the
/// defaults (the same parameters make_environment takes): the pair's registered batch where it has
/// one (EnvironmentEntry::make_batch), otherwise `capacity` scalar environments. Throws InputError
/// like make_environment, and for capacity < 1.
std::unique_ptr<BatchEnvironment> make_batch_environment(std::string_view id, std::string_view backend,
                                                         const ParamMap& params, int capacity,
                                                         const BatchOptions& options = {});

/// The SIMD batch of `env` (its parameters copied) when its registered pair has a SIMD kernel
/// (EnvironmentEntry::batch_is_simd) and `env` is of the kind the kernel batches, or nullptr.
std::unique_ptr<BatchEnvironment> make_simd_batch(const Environment& env, int capacity);

/// A batch of `capacity` scalar environments, each built by `make` (all of one kind), stepped on
/// `threads` threads (contiguous blocks of lanes; results do not depend on the number).
std::unique_ptr<BatchEnvironment> make_scalar_batch(const std::function<std::unique_ptr<Environment>()>& make,
                                                    int capacity, int threads = 1);

/// The SIMD instruction set the batch kernels dispatch to on this machine (e.g. "AVX2").
std::string_view batch_simd_target();

}  // namespace cipg
