#include "algorithms/evaluation.h"

#include <algorithm>
#include <atomic>
#include <span>

#include "algorithms/gibbs_kind.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/thread_pool.h"

namespace cipg {

namespace {

uint64_t environment_stream(uint64_t seed, int episode) { return derive_seed(seed, 2, static_cast<uint64_t>(episode)); }
uint64_t action_stream(uint64_t seed, int episode) { return derive_seed(seed, 1, static_cast<uint64_t>(episode)); }

}  // namespace

PolicyEvaluator::PolicyEvaluator(Environment& env, EvaluationOptions options) : env_(env), options_(std::move(options)) {
  require_input(options_.batch_size >= 1, "evaluation: batch_size " + std::to_string(options_.batch_size) +
                                              " is invalid; need >= 1");
  require_input(options_.threads >= 1, "evaluation: threads " + std::to_string(options_.threads) +
                                           " is invalid; need >= 1");
  simd_ = options_.batched && make_simd_batch(env_, 1) != nullptr;
}

PolicyEvaluator::~PolicyEvaluator() = default;

bool PolicyEvaluator::success(const StepResult& r) const {
  const EnvSpec::Goal goal = env_.spec().goal;
  if (r.fault) return false;  // a non-finite state is a failure, never a reached goal
  return (goal == EnvSpec::Goal::kSurvive && r.truncated) || (goal == EnvSpec::Goal::kReach && r.terminated);
}

bool PolicyEvaluator::run_one_at_a_time(Environment& env, const Policy& policy, std::span<double> scratch, int first,
                                        int stride, int episodes, uint64_t seed, bool greedy) {
  const EnvSpec& spec = env.spec();
  std::vector<double> obs(static_cast<size_t>(spec.observation.dim()));
  Rng action_rng;
  InterruptPoll<1024> poll;  // every 1024 steps, across episodes
  for (int e = first; e < episodes; e += stride) {
    env.reset(environment_stream(seed, e), obs);
    action_rng.reseed(action_stream(seed, e));
    Outcome& out = outcomes_[static_cast<size_t>(e)];
    StepResult r;
    do {
      const int action = greedy ? policy.mode(obs, scratch) : policy.act(obs, action_rng, scratch);
      r = env.step(action, obs);
      out.ret += r.reward;
      ++out.steps;
      if (poll.poll()) return false;
    } while (!r.done());
    out.success = success(r);
    out.fault = r.fault;
  }
  return true;
}

bool PolicyEvaluator::run_batched(const Policy& policy, int episodes, uint64_t seed, bool greedy) {
  const int capacity = std::min(episodes, options_.batch_size);
  if (!batch_ || batch_->capacity() != capacity) {
    batch_ = make_simd_batch(env_, capacity);
    const auto stride = static_cast<size_t>(batch_->stride());
    actions_.assign(stride, 0);
    episode_of_.assign(static_cast<size_t>(capacity), 0);
    action_rngs_.assign(static_cast<size_t>(capacity), Rng());
  }
  BatchEnvironment& batch = *batch_;
  const int stride = batch.stride();
  if (block_.size() < policy.block_scratch_size(stride)) block_.assign(policy.block_scratch_size(stride), 0.0);
  const double* obs[16];
  const int obs_dim = std::min(16, batch.spec().observation.dim());
  for (int c = 0; c < obs_dim; ++c) obs[c] = batch.observation(c);
  const std::span<const double* const> obs_rows(obs, static_cast<size_t>(obs_dim));
  lane_obs_.resize(static_cast<size_t>(obs_dim));
  const std::span<double> scratch(scratch_[0].data(), static_cast<size_t>(scratch_[0].size()));
  auto start = [&](int lane, int episode) {
    batch.reset_lane(lane, environment_stream(seed, episode));
    action_rngs_[static_cast<size_t>(lane)].reseed(action_stream(seed, episode));
    episode_of_[static_cast<size_t>(lane)] = episode;
  };
  int next = 0, count = 0;
  for (; count < capacity; ++count) start(count, next++);
  while (count > 0) {
    const ObservationBlock block{obs_rows, count, stride};
    const std::span<Rng> rngs(action_rngs_.data(), static_cast<size_t>(count));
    if (!policy.act_block(block, rngs, greedy, actions_, block_)) {
      for (int i = 0; i < count; ++i) {  // the kind has no block path: one lane at a time
        for (int c = 0; c < obs_dim; ++c) lane_obs_[static_cast<size_t>(c)] = obs[c][i];
        actions_[static_cast<size_t>(i)] = greedy ? policy.mode(lane_obs_, scratch)
                                                  : policy.act(lane_obs_, rngs[static_cast<size_t>(i)], scratch);
      }
    }
    batch.step(count, actions_);
    // from the back, so that a finished lane takes over the last active one (already handled)
    for (int i = count - 1; i >= 0; --i) {
      Outcome& out = outcomes_[static_cast<size_t>(episode_of_[static_cast<size_t>(i)])];
      out.ret += batch.reward(i);
      ++out.steps;
      if (!batch.terminated(i) && !batch.truncated(i)) continue;
      StepResult r;
      r.terminated = batch.terminated(i);
      r.truncated = batch.truncated(i);
      r.fault = batch.fault(i);
      out.success = success(r);
      out.fault = r.fault;
      if (next < episodes) {
        start(i, next++);
      } else {
        --count;
        batch.swap_lanes(i, count);
        std::swap(action_rngs_[static_cast<size_t>(i)], action_rngs_[static_cast<size_t>(count)]);
        std::swap(episode_of_[static_cast<size_t>(i)], episode_of_[static_cast<size_t>(count)]);
      }
    }
    if (interrupt_requested()) return false;
  }
  return true;
}

EpisodeStats PolicyEvaluator::evaluate(const Policy& policy, int episodes, uint64_t seed, bool greedy) {
  EpisodeStats stats;
  stats.episodes = episodes;
  if (episodes <= 0) return stats;
  outcomes_.assign(static_cast<size_t>(episodes), Outcome{});
  const int threads = simd_ ? 1 : std::max(1, std::min(options_.threads, episodes));
  if (scratch_.size() < static_cast<size_t>(threads)) scratch_.resize(static_cast<size_t>(threads));
  for (Eigen::VectorXd& s : scratch_)
    if (s.size() < static_cast<Eigen::Index>(policy.scratch_size())) s.setZero(static_cast<Eigen::Index>(policy.scratch_size()));
  auto scratch_of = [&](int t) {
    Eigen::VectorXd& s = scratch_[static_cast<size_t>(t)];
    return std::span<double>(s.data(), static_cast<size_t>(s.size()));
  };
  bool complete;
  if (simd_) {
    complete = run_batched(policy, episodes, seed, greedy);
  } else if (options_.threads > 1 && options_.make_environment && episodes > 1) {
    while (static_cast<int>(extra_envs_.size()) < threads - 1) extra_envs_.push_back(options_.make_environment());
    std::atomic<int> next_worker{0};
    std::atomic<bool> all_complete{true};
    // worker t runs episodes t, t + threads, ...: each episode's numbers come from its own streams
    run_workers(threads, [&] {
      const int t = next_worker.fetch_add(1);
      Environment& env = t == 0 ? env_ : *extra_envs_[static_cast<size_t>(t - 1)];
      if (!run_one_at_a_time(env, policy, scratch_of(t), t, threads, episodes, seed, greedy)) all_complete = false;
    });
    complete = all_complete;
  } else {
    complete = run_one_at_a_time(env_, policy, scratch_of(0), 0, 1, episodes, seed, greedy);
  }
  // sums in episode order: the same numbers however the episodes were run
  long long total_steps = 0;
  int successes = 0;
  double total_return = 0;
  for (size_t e = 0; e < outcomes_.size(); ++e) {
    const Outcome& o = outcomes_[e];
    total_steps += o.steps;
    successes += o.success ? 1 : 0;
    total_return += o.ret;
    if (o.fault && stats.faults++ == 0) {
      stats.first_fault_episode = static_cast<int>(e);
      stats.first_fault_step = o.steps;
    }
  }
  stats.interrupted = !complete;
  stats.mean_steps = static_cast<double>(total_steps) / episodes;
  stats.success_rate = static_cast<double>(successes) / episodes;
  stats.mean_return = total_return / episodes;
  return stats;
}

EpisodeStats evaluate_policy(Environment& env, const Policy& policy, int episodes, uint64_t seed, bool greedy,
                             const EvaluationOptions& options) {
  PolicyEvaluator evaluator(env, options);
  return evaluator.evaluate(policy, episodes, seed, greedy);
}

EpisodeStats evaluate_policy(Environment& env, const FeatureMap& features, const GibbsPolicy& policy, int episodes,
                             uint64_t seed, bool greedy, const EvaluationOptions& options) {
  // the caller keeps `features` alive for the call: a non-owning pointer
  const FeatureGibbsPolicy kind(std::shared_ptr<const FeatureMap>(std::shared_ptr<void>(), &features),
                                policy.parameters());
  return evaluate_policy(env, kind, episodes, seed, greedy, options);
}

}  // namespace cipg
