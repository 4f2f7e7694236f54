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
  const bool own = mode_ == AutoresetMode::kSameStep;
  rewards_out_ = own ? rewards_.data() : batch_->rewards();
  terminated_out_ = own ? terminated_.data() : batch_->terminated_flags();
  truncated_out_ = own ? truncated_.data() : batch_->truncated_flags();
}

void VectorEnvironment::gather(int lane, double* out) const {
  for (int c = 0; c < obs_dim_; ++c) out[c] = rows_[static_cast<size_t>(c)][lane];
}

namespace {

// out (n x D, row-major) = the transpose of the D rows: with D known the loop interleaves whole
// vectors (a strided store per component is about 1 ns a lane, as much as the car's kernel)
template <int D, class T>
void transpose_rows(const double* const* rows, int n, T* __restrict out) {
  const double* r[D];
  for (int c = 0; c < D; ++c) r[c] = rows[c];
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < D; ++c) out[static_cast<size_t>(i) * D + static_cast<size_t>(c)] = static_cast<T>(r[c][i]);
}

template <class T>
void transpose_rows(const double* const* rows, int d, int n, T* out) {
  switch (d) {
    case 1: return transpose_rows<1>(rows, n, out);
    case 2: return transpose_rows<2>(rows, n, out);
    case 3: return transpose_rows<3>(rows, n, out);
    case 4: return transpose_rows<4>(rows, n, out);
    case 6: return transpose_rows<6>(rows, n, out);
    default: break;
  }
  for (int c = 0; c < d; ++c) {
    const double* row = rows[c];
    T* col = out + c;
    for (int i = 0; i < n; ++i) col[static_cast<size_t>(i) * static_cast<size_t>(d)] = static_cast<T>(row[i]);
  }
}

// out[k] = a[k] | b[k] over whole vectors
void either(const uint8_t* __restrict a, const uint8_t* __restrict b, size_t n, uint8_t* __restrict out) {
  for (size_t k = 0; k < n; ++k) out[k] = a[k] | b[k];
}

}  // namespace

template <class T>
void VectorEnvironment::gather_all(T* out) const {
  transpose_rows(rows_.data(), obs_dim_, size(), out);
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
  gather_all(obs_.data());
}

void VectorEnvironment::step(std::span<const int64_t> actions) {
  advance(actions);
  gather_all(obs_.data());
}

void VectorEnvironment::step_into(std::span<const int64_t> actions, std::span<double> observations) {
  require_observations(observations.size());
  advance(actions);
  gather_all(observations.data());
}

void VectorEnvironment::step_into(std::span<const int64_t> actions, std::span<float> observations) {
  require_observations(observations.size());
  advance(actions);
  gather_all(observations.data());
}

void VectorEnvironment::require_observations(size_t values) const {
  const size_t want = static_cast<size_t>(size()) * static_cast<size_t>(obs_dim_);
  if (values != want)
    throw InputError(spec().id + ": step_into got room for " + std::to_string(values) + " observation values; " +
                     std::to_string(want) + " (N x d) are needed");
}

void VectorEnvironment::advance(std::span<const int64_t> actions) {
  const int n = size();
  if (static_cast<int>(actions.size()) != n)  // the message is built only on failure
    throw InputError(spec().id + ": got " + std::to_string(actions.size()) + " actions for " + std::to_string(n) +
                     " environments");
  const int64_t m = spec().num_actions();
  const bool next_step = mode_ == AutoresetMode::kNextStep;
  // one branch-free pass converts the actions and notes whether any is out of range; only then
  // does a second pass look for one that counts (an environment reset by this step in next-step
  // mode ignores its action) and name its environment
  const int64_t* __restrict in = actions.data();
  int* __restrict out = actions_.data();
  uint64_t bad = 0;
  for (int i = 0; i < n; ++i) {
    bad |= static_cast<uint64_t>(static_cast<uint64_t>(in[i]) >= static_cast<uint64_t>(m));
    out[i] = static_cast<int>(in[i]);
  }
  if (bad)
    for (int i = 0; i < n; ++i)
      if ((in[i] < 0 || in[i] >= m) && !(next_step && pending_[static_cast<size_t>(i)]))
        throw InputError(spec().id + ": action " + std::to_string(in[i]) + " of environment " + std::to_string(i) +
                         " is out of range; expected 0.." + std::to_string(m - 1));
  const size_t count = static_cast<size_t>(n);
  if (next_step) {
    // Gymnasium's next-step autoreset: an environment that ended in the last step is reset now
    // (reward 0, not done) instead of stepped; the outputs are the batch's buffers
    batch_->step(n, actions_, pending_);
    either(batch_->terminated_flags(), batch_->truncated_flags(), count, pending_.data());
  } else {
    batch_->step(n, actions_);
    std::copy_n(batch_->rewards(), count, rewards_.data());
    std::copy_n(batch_->terminated_flags(), count, terminated_.data());
    std::copy_n(batch_->truncated_flags(), count, truncated_.data());
    either(terminated_.data(), truncated_.data(), count, ended_.data());
    const size_t d = static_cast<size_t>(obs_dim_);
    for_each_flagged(ended_.data(), n, [&](int i) {
      gather(i, final_obs_.data() + static_cast<size_t>(i) * d);
      batch_->restart_lane(i);  // the flags and reward of this step stay in the output buffers
    });
  }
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
