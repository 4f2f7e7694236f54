#include "envs/batch_env.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/thread_pool.h"
#include "envs/registry.h"

namespace cipg {

namespace {

int padded(int capacity) { return (capacity + 15) / 16 * 16; }

// |x| <= this exactly when x is finite (false for NaN too): a compare that vectorises
constexpr double kLargestFinite = std::numeric_limits<double>::max();

// B scalar environments behind the batch interface: the fallback for every pair without a batch of
// its own. Lane i is environment envs_[i]; its observation is scattered into the block. The lanes
// are stepped in contiguous blocks on the pool's threads (each lane only touches its own
// environment and its own column of the block).
class ScalarBatch final : public BatchEnvironment {
 public:
  ScalarBatch(std::vector<std::unique_ptr<Environment>> envs, int capacity, int threads)
      : BatchEnvironment(envs.front()->spec(), capacity),
        envs_(std::move(envs)),
        obs_dim_(spec().observation.dim()),
        obs_(static_cast<size_t>(obs_dim_) * static_cast<size_t>(stride())),
        pool_(std::clamp(threads, 1, capacity)),
        step_body_([this](int begin, int end) { step_block(begin, end); }) {
    if (obs_dim_ > kMaxObservation) throw std::logic_error("scalar batch: observation dimension above 64");
  }

  void get_lane_state(int lane, std::span<double> state) const override { envs_[idx(lane)]->get_state(state); }
  std::string_view kind() const override { return "scalar"; }

 protected:
  void start_lane(int lane, uint64_t seed) override {
    envs_[idx(lane)]->seed(seed);
    continue_lane(lane);
  }
  void continue_lane(int lane) override {
    double obs[kMaxObservation];
    envs_[idx(lane)]->reset(std::span<double>(obs, static_cast<size_t>(obs_dim_)));
    scatter(lane, obs);
  }
  void write_lane(int lane, std::span<const double> state) override {
    double obs[kMaxObservation];
    envs_[idx(lane)]->set_state(state);
    envs_[idx(lane)]->observe(std::span<double>(obs, static_cast<size_t>(obs_dim_)));
    scatter(lane, obs);
  }
  void advance(int count, std::span<const int> actions, const uint8_t* restart) override {
    actions_ = actions;
    restart_ = restart;
    pool_.run(count, step_body_);
  }
  void swap_model_lanes(int a, int b) override {
    std::swap(envs_[idx(a)], envs_[idx(b)]);
    for (int c = 0; c < obs_dim_; ++c) std::swap(obs_[at(c, a)], obs_[at(c, b)]);
  }
  const double* observation_row(int component) const override { return &obs_[at(component, 0)]; }

 private:
  static constexpr int kMaxObservation = 64;
  static size_t idx(int lane) { return static_cast<size_t>(lane); }
  size_t at(int component, int lane) const {
    return static_cast<size_t>(component) * static_cast<size_t>(stride()) + idx(lane);
  }
  void scatter(int lane, const double* obs) {
    for (int c = 0; c < obs_dim_; ++c) obs_[at(c, lane)] = obs[c];
  }
  void step_block(int begin, int end) {
    double obs[kMaxObservation];
    const std::span<double> o(obs, static_cast<size_t>(obs_dim_));
    for (int i = begin; i < end; ++i) {
      if (restart_ && restart_[i]) continue;
      const StepResult r = envs_[idx(i)]->step(actions_[idx(i)], o);
      reward_[idx(i)] = r.reward;
      terminated_[idx(i)] = r.terminated ? 1 : 0;
      scatter(i, obs);
    }
  }

  std::vector<std::unique_ptr<Environment>> envs_;
  int obs_dim_;
  std::vector<double> obs_;
  WorkerPool pool_;
  std::span<const int> actions_;
  const uint8_t* restart_ = nullptr;
  std::function<void(int, int)> step_body_;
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

void BatchEnvironment::step(int count, std::span<const int> actions) { step(count, actions, {}); }

void BatchEnvironment::step(int count, std::span<const int> actions, std::span<const uint8_t> restart) {
  if (count < 0 || count > capacity_ || static_cast<int>(actions.size()) < count)
    throw InputError(spec_.id + " batch: cannot step " + std::to_string(count) + " lanes with " +
                     std::to_string(actions.size()) + " actions; expected 0.." + std::to_string(capacity_) +
                     " lanes and one action each");
  if (!restart.empty() && static_cast<int>(restart.size()) < count)
    throw InputError(spec_.id + " batch: " + std::to_string(restart.size()) + " restart flags for " +
                     std::to_string(count) + " lanes");
  const uint8_t* again = restart.empty() ? nullptr : restart.data();
  const int m = spec_.num_actions();
  // the checks and counters are branch-free loops over restrict-qualified locals (a byte store
  // could alias any pointer, which would keep the loops scalar); only when an action is out of range
  // does a second pass look for one that counts (a restarting lane ignores its action) and name it
  const int* __restrict a = actions.data();
  unsigned bad = 0;
  for (int i = 0; i < count; ++i) bad |= static_cast<unsigned>(a[i]) >= static_cast<unsigned>(m);
  if (bad)
    for (int i = 0; i < count; ++i)
      if ((a[i] < 0 || a[i] >= m) && !(again && again[i]))
        throw InputError(spec_.id + " batch: action " + std::to_string(a[i]) + " of lane " + std::to_string(i) +
                         " is out of range; expected 0.." + std::to_string(m - 1));
  advance(count, actions, again);
  // a lane whose observation is not finite ends as a failure and a fault (as Environment::step)
  // (restrict-qualified locals: a byte store through a member vector keeps these loops scalar)
  uint8_t* __restrict fault = fault_.data();
  uint8_t* __restrict ended = terminated_.data();
  const int dims = spec_.observation.dim();
  for (int i = 0; i < count; ++i) fault[i] = 0;
  for (int c = 0; c < dims; ++c) {
    const double* __restrict row = observation_row(c);
    for (int i = 0; i < count; ++i) fault[i] |= static_cast<uint8_t>(!(std::fabs(row[i]) <= kLargestFinite));
  }
  for (int i = 0; i < count; ++i) ended[i] |= fault[i];
  const int limit = spec_.max_episode_steps;
  int* __restrict elapsed = elapsed_.data();
  uint8_t* __restrict truncated = truncated_.data();
  const uint8_t* __restrict terminated = terminated_.data();
  for (int i = 0; i < count; ++i) {
    const int e = elapsed[i] + 1;
    elapsed[i] = e;
    truncated[i] = static_cast<uint8_t>(static_cast<unsigned>(terminated[i] == 0) & static_cast<unsigned>(e >= limit));
  }
  if (again) for_each_flagged(again, count, [this](int i) { restart_lane(i); });
}

void BatchEnvironment::restart_lane(int lane) {
  continue_lane(lane);
  const auto i = static_cast<size_t>(lane);
  elapsed_[i] = 0;
  reward_[i] = 0;
  terminated_[i] = truncated_[i] = fault_[i] = 0;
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
                                                    int capacity, int threads) {
  require_capacity(capacity);
  std::vector<std::unique_ptr<Environment>> envs;
  envs.reserve(static_cast<size_t>(capacity));
  for (int i = 0; i < capacity; ++i) envs.push_back(make());
  return std::make_unique<ScalarBatch>(std::move(envs), capacity, threads);
}

std::unique_ptr<BatchEnvironment> make_batch_environment(std::string_view id, std::string_view backend,
                                                         const ParamMap& params, int capacity,
                                                         const BatchOptions& options) {
  require_capacity(capacity);
  const EnvironmentEntry& entry = find_environment(id, backend);
  std::unique_ptr<Environment> first = entry.make(params);
  if (entry.make_batch && options.registered)
    if (auto batch = entry.make_batch(*first, capacity, options)) return batch;
  return make_scalar_batch(
      [&]() -> std::unique_ptr<Environment> { return first ? std::move(first) : entry.make(params); }, capacity,
      options.threads);
}

std::unique_ptr<BatchEnvironment> make_simd_batch(const Environment& env, int capacity) {
  if (capacity < 1) return nullptr;
  const EnvironmentEntry* entry = lookup_environment(env.spec().id, env.spec().backend);
  if (!entry || !entry->batch_is_simd || !entry->make_batch) return nullptr;
  return entry->make_batch(env, capacity, BatchOptions{});
}

}  // namespace cipg
