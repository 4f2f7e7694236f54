#include "python/src/vector_env.h"

#include <algorithm>
#include <stdexcept>

namespace cipg::python {

BlockWorkers::BlockWorkers(int threads) : pid_(::getpid()) {
  if (threads < 1) throw std::invalid_argument("BlockWorkers: threads must be >= 1");
  for (int t = 1; t < threads; ++t) helpers_.emplace_back([this, t] { helper(t); });
}

BlockWorkers::~BlockWorkers() {
  if (pid_ != ::getpid()) {  // a forked child: the helpers live in the parent only
    for (auto& t : helpers_) t.detach();
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  start_.notify_all();
  for (auto& t : helpers_) t.join();
}

void BlockWorkers::run_block(int index) {
  const long long n = n_, t = threads();
  const int begin = static_cast<int>(n * index / t), end = static_cast<int>(n * (index + 1) / t);
  if (begin < end) (*body_)(begin, end);
}

void BlockWorkers::helper(int index) {
  long long seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
    }
    std::exception_ptr error;
    try {
      run_block(index);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (error && !error_) error_ = error;
    if (--pending_ == 0) done_.notify_one();
  }
}

void BlockWorkers::run(int n, const std::function<void(int, int)>& body) {
  if (helpers_.empty() || pid_ != ::getpid()) {  // no helpers, or a forked child's copy of them
    body(0, n);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = &body;
    n_ = n;
    pending_ = static_cast<int>(helpers_.size());
    error_ = nullptr;
    ++generation_;
  }
  start_.notify_all();
  std::exception_ptr error;
  try {
    run_block(0);
  } catch (...) {
    error = std::current_exception();
  }
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return pending_ == 0; });
  if (!error) error = error_;
  if (error) std::rethrow_exception(error);
}

BatchedEnvironments::BatchedEnvironments(std::vector<std::unique_ptr<Environment>> envs, int threads,
                                         AutoresetMode mode)
    : envs_(std::move(envs)),
      obs_dim_(envs_.empty() ? 0 : envs_[0]->spec().observation.dim()),
      mode_(mode),
      workers_(std::clamp(threads, 1, std::max(1, static_cast<int>(envs_.size())))) {
  if (envs_.empty()) throw std::invalid_argument("BatchedEnvironments: no environments");
  const size_t n = envs_.size(), d = static_cast<size_t>(obs_dim_);
  obs_.assign(n * d, 0.0);
  final_obs_.assign(n * d, 0.0);
  rewards_.assign(n, 0.0);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  ended_.assign(n, 0);
  pending_reset_.assign(n, 0);
  step_body_ = [this](int begin, int end) { step_block(begin, end); };
  reset_body_ = [this](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      const auto k = static_cast<size_t>(i);
      std::span<double> obs(obs_.data() + k * obs_dim_, static_cast<size_t>(obs_dim_));
      if (!seeds_.empty() && seeds_[k])
        envs_[k]->reset(*seeds_[k], obs);
      else
        envs_[k]->reset(obs);
      rewards_[k] = 0;
      terminated_[k] = truncated_[k] = ended_[k] = pending_reset_[k] = 0;
    }
  };
}

void BatchedEnvironments::reset(std::span<const std::optional<uint64_t>> seeds) {
  if (!seeds.empty() && seeds.size() != envs_.size())
    throw std::invalid_argument("BatchedEnvironments::reset: one seed per environment expected");
  seeds_ = seeds;
  workers_.run(size(), reset_body_);
  seeds_ = {};
}

void BatchedEnvironments::step(std::span<const int64_t> actions) {
  if (actions.size() != envs_.size())
    throw std::invalid_argument("BatchedEnvironments::step: one action per environment expected");
  actions_ = actions;
  workers_.run(size(), step_body_);
  actions_ = {};
}

void BatchedEnvironments::step_block(int begin, int end) {
  const auto d = static_cast<size_t>(obs_dim_);
  for (int i = begin; i < end; ++i) {
    const auto k = static_cast<size_t>(i);
    Environment& env = *envs_[k];
    std::span<double> obs(obs_.data() + k * d, d);
    if (mode_ == AutoresetMode::kNextStep && pending_reset_[k]) {
      // Gymnasium's next-step autoreset: this call resets the ended environment, reward 0, not done
      env.reset(obs);
      rewards_[k] = 0;
      terminated_[k] = truncated_[k] = pending_reset_[k] = 0;
      continue;
    }
    const StepResult r = env.step(static_cast<int>(actions_[k]), obs);
    rewards_[k] = r.reward;
    terminated_[k] = r.terminated ? 1 : 0;
    truncated_[k] = r.truncated ? 1 : 0;
    if (mode_ == AutoresetMode::kNextStep) {
      pending_reset_[k] = r.done() ? 1 : 0;
    } else {
      ended_[k] = r.done() ? 1 : 0;
      if (r.done()) {
        std::copy(obs.begin(), obs.end(), final_obs_.begin() + static_cast<std::ptrdiff_t>(k * d));
        env.reset(obs);
      }
    }
  }
}

}  // namespace cipg::python
