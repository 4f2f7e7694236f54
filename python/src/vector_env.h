#pragma once
// N environments stepped together inside C++ (no Python per step): the engine of cipg.VectorEnv.
// It owns the batched output buffers (observations N x d, rewards, terminated and truncated
// flags), which Python reads as NumPy views, and applies Gymnasium's autoreset rule after each
// step. The environments are split into contiguous blocks, one per thread; every environment has
// its own RNG stream, so results do not depend on the number of threads.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include <unistd.h>

#include "envs/environment.h"
#include "python/src/object_guard.h"

namespace cipg::python {

/// Gymnasium 1.x's two autoreset modes of a vector environment.
enum class AutoresetMode {
  kNextStep,  ///< an ended environment is reset by the next step() call (its action is ignored)
  kSameStep,  ///< an ended environment is reset in the same step; its last observation is kept aside
};

/// A fixed set of helper threads that run one body over contiguous index blocks; the calling
/// thread runs the first block. Nothing is allocated per run. In a child process forked after they
/// started, the helpers do not exist: run() does every block in the calling thread (the same
/// results: blocks are independent) and the destructor leaves them alone (issue 29, class 6). (core/thread_pool.h's run_workers
/// starts and joins its threads on every call; a step of a few analytic environments is shorter
/// than that.)
class BlockWorkers {
 public:
  /// Starts threads - 1 helper threads (threads >= 1).
  explicit BlockWorkers(int threads);
  ~BlockWorkers();
  BlockWorkers(const BlockWorkers&) = delete;
  BlockWorkers& operator=(const BlockWorkers&) = delete;

  /// Calls body(begin, end) on blocks covering [0, n), one block per thread, and waits for all;
  /// rethrows the first exception a block threw.
  void run(int n, const std::function<void(int, int)>& body);
  /// Number of threads, the caller's included.
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

 private:
  void helper(int index);
  void run_block(int index);
  std::vector<std::thread> helpers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const std::function<void(int, int)>* body_ = nullptr;
  int n_ = 0;
  long long generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
  pid_t pid_;  // the process that started the helpers
};

/// The batched environments and their output buffers.
class BatchedEnvironments {
 public:
  /// Takes `envs` (at least one, all with the same spec dimensions) stepped on `threads` threads.
  BatchedEnvironments(std::vector<std::unique_ptr<Environment>> envs, int threads, AutoresetMode mode);

  /// Resets every environment: environment i is reseeded with seeds[i] when it has a value, else
  /// continues its RNG stream. `seeds` is empty (continue all) or has one entry per environment.
  void reset(std::span<const std::optional<uint64_t>> seeds);
  /// Steps every environment with actions[i] (already checked to lie in [0, num_actions)).
  void step(std::span<const int64_t> actions);

  /// Number of environments N.
  int size() const { return static_cast<int>(envs_.size()); }
  /// Observation dimension d.
  int obs_dim() const { return obs_dim_; }
  /// Environment i.
  Environment& env(int i) { return *envs_[static_cast<size_t>(i)]; }
  /// Threads used by step() and reset().
  int threads() const { return workers_.threads(); }
  /// The autoreset mode.
  AutoresetMode mode() const { return mode_; }

  /// Observations (N x d, row-major): after a step, the next observations (same-step mode: the
  /// start observation of an environment that just ended).
  double* observations() { return obs_.data(); }
  /// Rewards (N).
  double* rewards() { return rewards_.data(); }
  /// Terminated flags (N, 0 or 1).
  uint8_t* terminated() { return terminated_.data(); }
  /// Truncated flags (N, 0 or 1).
  uint8_t* truncated() { return truncated_.data(); }
  /// Same-step mode: the last observation of each environment that ended in this step (N x d;
  /// rows of the others are stale), flagged by ended().
  double* final_observations() { return final_obs_.data(); }
  /// Same-step mode: 1 where the environment ended in this step and was reset.
  uint8_t* ended() { return ended_.data(); }
  /// Next-step mode: 1 where the next step() will reset instead of stepping.
  const uint8_t* pending_reset() const { return pending_reset_.data(); }
  /// Held by every bound method (python/src/object_guard.h): one object, one call at a time.
  ObjectGuard guard;

 private:
  void step_block(int begin, int end);
  std::vector<std::unique_ptr<Environment>> envs_;
  int obs_dim_;
  AutoresetMode mode_;
  BlockWorkers workers_;
  std::vector<double> obs_, rewards_, final_obs_;
  std::vector<uint8_t> terminated_, truncated_, ended_, pending_reset_;
  std::span<const int64_t> actions_;
  std::span<const std::optional<uint64_t>> seeds_;
  std::function<void(int, int)> step_body_, reset_body_;
};

}  // namespace cipg::python
