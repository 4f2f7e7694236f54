#include "envs/batch_env.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "core/error.h"
#include "envs/registry.h"

namespace cipg {

namespace {

int padded(int capacity) { return (capacity + 15) / 16 * 16; }

// B scalar environments behind the batch interface: the fallback for every environment without a
// SIMD batch. Lane i is environment envs_[i]; its observation is scattered into the block.
class ScalarBatch final : public BatchEnvironment {
 public:
  ScalarBatch(std::vector<std::unique_ptr<Environment>> envs, int capacity)
      : BatchEnvironment(envs.front()->spec(), capacity),
        envs_(std::move(envs)),
        obs_dim_(spec().observation.dim()),
        obs_(static_cast<size_t>(obs_dim_) * static_cast<size_t>(stride())),
        lane_obs_(static_cast<size_t>(obs_dim_)) {}

  void get_lane_state(int lane, std::span<double> state) const override { envs_[idx(lane)]->get_state(state); }

 protected:
  void start_lane(int lane, uint64_t seed) override {
    envs_[idx(lane)]->reset(seed, lane_obs_);
    scatter(lane);
  }
  void write_lane(int lane, std::span<const double> state) override {
    envs_[idx(lane)]->set_state(state);
    envs_[idx(lane)]->observe(lane_obs_);
    scatter(lane);
  }
  void advance(int count, std::span<const int> actions) override {
    for (int i = 0; i < count; ++i) {
      const StepResult r = envs_[idx(i)]->step(actions[idx(i)], lane_obs_);
      reward_[idx(i)] = r.reward;
      terminated_[idx(i)] = r.terminated ? 1 : 0;
      scatter(i);
    }
  }
  void swap_model_lanes(int a, int b) override {
    std::swap(envs_[idx(a)], envs_[idx(b)]);
    for (int c = 0; c < obs_dim_; ++c) std::swap(obs_[at(c, a)], obs_[at(c, b)]);
  }
  const double* observation_row(int component) const override { return &obs_[at(component, 0)]; }

 private:
  static size_t idx(int lane) { return static_cast<size_t>(lane); }
  size_t at(int component, int lane) const {
    return static_cast<size_t>(component) * static_cast<size_t>(stride()) + idx(lane);
  }
  void scatter(int lane) {
    for (int c = 0; c < obs_dim_; ++c) obs_[at(c, lane)] = lane_obs_[idx(c)];
  }

  std::vector<std::unique_ptr<Environment>> envs_;
  int obs_dim_;
  std::vector<double> obs_;
  std::vector<double> lane_obs_;
};

void require_capacity(int capacity) {
  require_input(capacity >= 1, "batch environment: capacity " + std::to_string(capacity) + " is invalid; need >= 1");
}

}  // namespace

BatchEnvironment::BatchEnvironment(EnvSpec spec, int capacity)
    : reward_(static_cast<size_t>(capacity)),
      terminated_(static_cast<size_t>(capacity)),
      spec_(std::move(spec)),
      capacity_(capacity),
      stride_(padded(capacity)),
      truncated_(static_cast<size_t>(capacity)),
      fault_(static_cast<size_t>(capacity)),
      elapsed_(static_cast<size_t>(capacity)) {}

std::string BatchEnvironment::check_lane_state(std::span<const double>) const { return ""; }

void BatchEnvironment::reset_lane(int lane, uint64_t seed) {
  start_lane(lane, seed);
  const auto i = static_cast<size_t>(lane);
  elapsed_[i] = 0;
  reward_[i] = 0;
  terminated_[i] = truncated_[i] = fault_[i] = 0;
}

void BatchEnvironment::set_lane_state(int lane, std::span<const double> state) {
  require_input(lane >= 0 && lane < capacity_, spec_.id + " batch: lane " + std::to_string(lane) +
                                                   " is out of range; expected 0.." + std::to_string(capacity_ - 1));
  std::string error = check_in_box(spec_.state, state, "state");
  if (!error.empty()) throw InputError(spec_.id + " " + error);
  error = check_lane_state(state);
  if (!error.empty()) throw InputError(error);
  write_lane(lane, state);
  const auto i = static_cast<size_t>(lane);
  elapsed_[i] = 0;
  terminated_[i] = truncated_[i] = fault_[i] = 0;
}

void BatchEnvironment::step(int count, std::span<const int> actions) {
  if (count < 0 || count > capacity_ || static_cast<int>(actions.size()) < count)
    throw InputError(spec_.id + " batch: cannot step " + std::to_string(count) + " lanes with " +
                     std::to_string(actions.size()) + " actions; expected 0.." + std::to_string(capacity_) +
                     " lanes and one action each");
  const int m = spec_.num_actions();
  for (int i = 0; i < count; ++i)
    if (actions[static_cast<size_t>(i)] < 0 || actions[static_cast<size_t>(i)] >= m)
      throw InputError(spec_.id + " batch: action " + std::to_string(actions[static_cast<size_t>(i)]) + " of lane " +
                       std::to_string(i) + " is out of range; expected 0.." + std::to_string(m - 1));
  advance(count, actions);
  // a lane whose observation is not finite ends as a failure and a fault (as Environment::step)
  const int dim = spec_.observation.dim();
  for (size_t i = 0; i < static_cast<size_t>(count); ++i) fault_[i] = 0;
  for (int c = 0; c < dim; ++c) {
    const double* row = observation_row(c);
    for (size_t i = 0; i < static_cast<size_t>(count); ++i) if (!std::isfinite(row[i])) fault_[i] = 1;
  }
  const int limit = spec_.max_episode_steps;
  for (size_t i = 0; i < static_cast<size_t>(count); ++i) {
    ++elapsed_[i];
    if (fault_[i]) terminated_[i] = 1;
    truncated_[i] = terminated_[i] == 0 && elapsed_[i] >= limit ? 1 : 0;
  }
}

void BatchEnvironment::swap_lanes(int a, int b) {
  if (a == b) return;
  swap_model_lanes(a, b);
  const auto i = static_cast<size_t>(a), j = static_cast<size_t>(b);
  std::swap(reward_[i], reward_[j]);
  std::swap(terminated_[i], terminated_[j]);
  std::swap(truncated_[i], truncated_[j]);
  std::swap(fault_[i], fault_[j]);
  std::swap(elapsed_[i], elapsed_[j]);
}

std::unique_ptr<BatchEnvironment> make_scalar_batch(const std::function<std::unique_ptr<Environment>()>& make,
                                                    int capacity) {
  require_capacity(capacity);
  std::vector<std::unique_ptr<Environment>> envs;
  envs.reserve(static_cast<size_t>(capacity));
  for (int i = 0; i < capacity; ++i) envs.push_back(make());
  return std::make_unique<ScalarBatch>(std::move(envs), capacity);
}

std::unique_ptr<BatchEnvironment> make_batch_environment(std::string_view id, std::string_view backend,
                                                         const ParamMap& params, int capacity,
                                                         const BatchOptions& options) {
  require_capacity(capacity);
  const EnvironmentEntry& entry = find_environment(id, backend);
  std::unique_ptr<Environment> first = entry.make(params);
  if (entry.make_batch)
    if (auto batch = entry.make_batch(*first, capacity, options)) return batch;
  return make_scalar_batch(
      [&]() -> std::unique_ptr<Environment> { return first ? std::move(first) : entry.make(params); }, capacity);
}

std::unique_ptr<BatchEnvironment> make_simd_batch(const Environment& env, int capacity) {
  if (capacity < 1) return nullptr;
  const EnvironmentEntry* entry = lookup_environment(env.spec().id, env.spec().backend);
  if (!entry || !entry->batch_is_simd || !entry->make_batch) return nullptr;
  return entry->make_batch(env, capacity, BatchOptions{});
}

}  // namespace cipg
