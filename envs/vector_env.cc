#include "envs/vector_env.h"

#include <algorithm>
#include <string>
#include <utility>

#include "core/error.h"

namespace cipg {

VectorEnvironment::VectorEnvironment(std::unique_ptr<BatchEnvironment> batch, AutoresetMode mode)
    : batch_(std::move(batch)), mode_(mode), obs_dim_(batch_->spec().observation.dim()) {
  const size_t n = static_cast<size_t>(batch_->capacity()), d = static_cast<size_t>(obs_dim_);
  for (int c = 0; c < obs_dim_; ++c) rows_.push_back(batch_->observation(c));
  actions_.assign(n, 0);
  obs_.assign(n * d, 0.0);
  final_obs_.assign(n * d, 0.0);
  rewards_.assign(n, 0.0);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  ended_.assign(n, 0);
  pending_.assign(n, 0);
}

void VectorEnvironment::gather(int lane, double* out) const {
  for (int c = 0; c < obs_dim_; ++c) out[c] = rows_[static_cast<size_t>(c)][lane];
}

void VectorEnvironment::gather_all() {
  const int n = size();
  const size_t d = static_cast<size_t>(obs_dim_);
  for (int c = 0; c < obs_dim_; ++c) {
    const double* row = rows_[static_cast<size_t>(c)];
    double* out = obs_.data() + c;
    for (int i = 0; i < n; ++i) out[static_cast<size_t>(i) * d] = row[i];
  }
}

void VectorEnvironment::reset(std::span<const std::optional<uint64_t>> seeds, std::span<const uint8_t> mask) {
  const int n = size();
  require_input(seeds.empty() || static_cast<int>(seeds.size()) == n,
                "reset: got " + std::to_string(seeds.size()) + " seeds for " + std::to_string(n) + " environments");
  require_input(mask.empty() || static_cast<int>(mask.size()) == n,
                "reset: got a mask of " + std::to_string(mask.size()) + " flags for " + std::to_string(n) +
                    " environments");
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<size_t>(i);
    if (!mask.empty() && !mask[k]) continue;
    if (!seeds.empty() && seeds[k])
      batch_->reset_lane(i, *seeds[k]);
    else
      batch_->restart_lane(i);
    rewards_[k] = 0;
    terminated_[k] = truncated_[k] = ended_[k] = pending_[k] = 0;
  }
  gather_all();
}

void VectorEnvironment::step(std::span<const int64_t> actions) {
  const int n = size();
  require_input(static_cast<int>(actions.size()) == n, spec().id + ": got " + std::to_string(actions.size()) +
                                                           " actions for " + std::to_string(n) + " environments");
  const int64_t m = spec().num_actions();
  const bool next_step = mode_ == AutoresetMode::kNextStep;
  // one branch-free pass converts and checks the actions (an environment reset by this step in
  // next-step mode ignores its action); the error path finds the environment
  const int64_t* __restrict in = actions.data();
  int* __restrict out = actions_.data();
  const uint8_t* __restrict pending = pending_.data();
  unsigned bad = 0;
  for (int i = 0; i < n; ++i) {
    bad |= static_cast<uint64_t>(in[i]) >= static_cast<uint64_t>(m) && !(next_step && pending[i]);
    out[i] = static_cast<int>(in[i]);
  }
  if (bad)
    for (int i = 0; i < n; ++i)
      if ((in[i] < 0 || in[i] >= m) && !(next_step && pending[i]))
        throw InputError(spec().id + ": action " + std::to_string(in[i]) + " of environment " + std::to_string(i) +
                         " is out of range; expected 0.." + std::to_string(m - 1));
  const size_t count = static_cast<size_t>(n);
  if (next_step) {
    // Gymnasium's next-step autoreset: an environment that ended in the last step is reset now
    // (reward 0, not done) instead of stepped
    batch_->step(n, actions_, pending_);
  } else {
    batch_->step(n, actions_);
  }
  std::copy_n(batch_->rewards(), count, rewards_.data());
  std::copy_n(batch_->terminated_flags(), count, terminated_.data());
  std::copy_n(batch_->truncated_flags(), count, truncated_.data());
  uint8_t* __restrict done = next_step ? pending_.data() : ended_.data();
  const uint8_t* __restrict term = terminated_.data();
  const uint8_t* __restrict trunc = truncated_.data();
  for (size_t k = 0; k < count; ++k) done[k] = term[k] | trunc[k];
  if (!next_step) {
    const size_t d = static_cast<size_t>(obs_dim_);
    for (int i = 0; i < n; ++i) {
      if (!ended_[static_cast<size_t>(i)]) continue;
      gather(i, final_obs_.data() + static_cast<size_t>(i) * d);
      batch_->restart_lane(i);  // the flags and reward of this step stay in the output buffers
    }
  }
  gather_all();
}

void VectorEnvironment::get_state(int i, std::span<double> state) const {
  require_input(i >= 0 && i < size(),
                "environment index " + std::to_string(i) + " is outside [0, " + std::to_string(size() - 1) + "]");
  require_input(static_cast<int>(state.size()) == spec().state.dim(),
                "get_state: a state of " + std::to_string(spec().state.dim()) + " values is expected");
  batch_->get_lane_state(i, state);
}

std::unique_ptr<VectorEnvironment> make_vector_environment(std::string_view id, std::string_view backend,
                                                           const ParamMap& params, int num_envs,
                                                           const VectorOptions& options) {
  require_input(num_envs >= 1, "vector environment: num_envs = " + std::to_string(num_envs) + " is invalid; need >= 1");
  require_input(options.threads >= 1,
                "vector environment: threads = " + std::to_string(options.threads) + " is invalid; need >= 1");
  BatchOptions batch;
  batch.threads = options.threads;
  batch.registered = options.registered_batch;
  return std::make_unique<VectorEnvironment>(make_batch_environment(id, backend, params, num_envs, batch),
                                             options.autoreset);
}

}  // namespace cipg
