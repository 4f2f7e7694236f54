#pragma once
// The SIMD batch of a problem: its Rules (envs/model.h) for everything per lane (start states,
// inputs, rewards) and a kernel that advances every lane's state at once.
//
// The state is a structure of arrays: row c holds component c of every lane, stride() values long
// (capacity rounded up to a multiple of 16, so a kernel may run whole vectors past the last lane).
// A kernel advances lanes [0, count) in place under the per-lane inputs and writes done[i] = 1 where
// lane i reached a terminal state (0 elsewhere). It must not depend on count or on its lane index
// beyond which lanes it computes, so that a lane's result does not depend on the batch size. The
// observation rows are the first observation.dim() state rows (the problems of envs/ observe a prefix
// of their state); a problem that observes something else keeps `observation_is_state_prefix` false
// and its observation rows are filled from Rules::observe lane by lane.
//
// A problem registers its kernel with its analytic entry: entry.make_batch = simd_batch<Rules, Dynamics>(kernel).

#include <cstddef>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "envs/batch_env.h"
#include "envs/model.h"

namespace cipg {

/// Advances lanes [0, count) of the state rows (state_rows[c][i]) under input[i]; writes done[i].
template <class Params>
using BatchKernel = void (*)(const Params& p, double* const* state_rows, const double* input, double* done, int count);

/// The SIMD batch of problem `Rules` with kernel `kernel` (see the file comment).
template <class Rules>
class SimdBatch final : public BatchEnvironment {
 public:
  using Params = typename Rules::Params;

  /// `capacity` lanes of the problem built with `params` and `spec` (the scalar environment's).
  SimdBatch(const Params& params, EnvSpec spec, BatchKernel<Params> kernel, bool observation_is_state_prefix,
            int capacity)
      : BatchEnvironment(std::move(spec), capacity),
        p_(params),
        kernel_(kernel),
        dim_(this->spec().state.dim()),
        obs_dim_(this->spec().observation.dim()),
        prefix_(observation_is_state_prefix),
        rows_(static_cast<size_t>(dim_) * static_cast<size_t>(stride())),
        obs_(prefix_ ? 0 : static_cast<size_t>(obs_dim_) * static_cast<size_t>(stride())),
        input_(static_cast<size_t>(stride())),
        done_(static_cast<size_t>(stride())),
        rngs_(static_cast<size_t>(capacity)),
        row_ptrs_(static_cast<size_t>(dim_)) {
    if (dim_ > kMaxStateDim || obs_dim_ > kMaxStateDim)
      throw std::logic_error("SimdBatch: state or observation dimension above 16");
    for (int c = 0; c < dim_; ++c) row_ptrs_[static_cast<size_t>(c)] = &rows_[at(c, 0)];
  }

  void get_lane_state(int lane, std::span<double> state) const override {
    for (int c = 0; c < dim_; ++c) state[static_cast<size_t>(c)] = rows_[at(c, lane)];
  }
  std::string_view kind() const override { return "simd"; }

 protected:
  void start_lane(int lane, uint64_t seed) override {
    rngs_[static_cast<size_t>(lane)].reseed(seed);
    continue_lane(lane);
  }
  void continue_lane(int lane) override {
    double state[kMaxStateDim] = {};
    const std::span<double> s(state, static_cast<size_t>(dim_));
    Rules::start_state(p_, rngs_[static_cast<size_t>(lane)], s);
    write_lane(lane, s);
  }
  void write_lane(int lane, std::span<const double> state) override {
    for (int c = 0; c < dim_; ++c) rows_[at(c, lane)] = state[static_cast<size_t>(c)];
    if (!prefix_) observe_lane(lane);
  }
  void advance(int count, std::span<const int> actions, const uint8_t* restart) override {
    if (restart) {
      for (size_t i = 0; i < static_cast<size_t>(count); ++i)
        input_[i] = restart[i] ? 0.0 : Rules::input(p_, actions[i], rngs_[i]);  // a restarting lane draws nothing
    } else {
      for (size_t i = 0; i < static_cast<size_t>(count); ++i) input_[i] = Rules::input(p_, actions[i], rngs_[i]);
    }
    kernel_(p_, row_ptrs_.data(), input_.data(), done_.data(), count);
    for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
      terminated_[i] = done_[i] != 0 ? 1 : 0;
      reward_[i] = Rules::reward(p_, terminated_[i] != 0);
    }
    if (!prefix_)
      for (int i = 0; i < count; ++i) observe_lane(i);
  }
  void swap_model_lanes(int a, int b) override {
    for (int c = 0; c < dim_; ++c) std::swap(rows_[at(c, a)], rows_[at(c, b)]);
    for (int c = 0; c < (prefix_ ? 0 : obs_dim_); ++c) std::swap(obs_[at(c, a)], obs_[at(c, b)]);
    std::swap(rngs_[static_cast<size_t>(a)], rngs_[static_cast<size_t>(b)]);
  }
  const double* observation_row(int component) const override {
    return prefix_ ? &rows_[at(component, 0)] : &obs_[at(component, 0)];
  }
  std::string check_lane_state(std::span<const double> state) const override {
    if constexpr (requires { Rules::check_state(p_, state); })
      return Rules::check_state(p_, state);
    else
      return "";
  }

 private:
  static constexpr int kMaxStateDim = 16;
  size_t at(int component, int lane) const {
    return static_cast<size_t>(component) * static_cast<size_t>(stride()) + static_cast<size_t>(lane);
  }
  void observe_lane(int lane) {
    double state[kMaxStateDim] = {}, obs[kMaxStateDim] = {};
    get_lane_state(lane, std::span<double>(state, static_cast<size_t>(dim_)));
    Rules::observe(p_, Rules::read(std::span<const double>(state, static_cast<size_t>(dim_))),
                   std::span<double>(obs, static_cast<size_t>(obs_dim_)));
    for (int c = 0; c < obs_dim_; ++c) obs_[at(c, lane)] = obs[c];
  }

  Params p_;
  BatchKernel<Params> kernel_;
  int dim_, obs_dim_;
  bool prefix_;
  std::vector<double> rows_;   // state rows
  std::vector<double> obs_;    // observation rows when they are not the state's
  std::vector<double> input_;  // per-lane input of the step (noise included)
  std::vector<double> done_;   // per-lane 1 on a terminal state
  std::vector<Rng> rngs_;      // per-lane stream (start states, noise)
  std::vector<double*> row_ptrs_;
};

/// The make_batch of the analytic entry ModelEnvironment<Rules, Dynamics> with SIMD kernel `kernel`:
/// a SimdBatch of the prototype's parameters, or null when the prototype is not of that type.
template <class Rules, class Dynamics>
BatchFactory simd_batch(BatchKernel<typename Rules::Params> kernel, bool observation_is_state_prefix = true) {
  return [kernel, observation_is_state_prefix](const Environment& prototype, int capacity,
                                               const BatchOptions&) -> std::unique_ptr<BatchEnvironment> {
    const auto* env = dynamic_cast<const ModelEnvironment<Rules, Dynamics>*>(&prototype);
    if (!env) return nullptr;
    return std::make_unique<SimdBatch<Rules>>(env->params(), env->spec(), kernel, observation_is_state_prefix,
                                              capacity);
  };
}

}  // namespace cipg
