#pragma once
// The thread pools of the suite: run_workers starts a number of threads running one body and joins
// them (long jobs: experiment runs, evaluation episodes); WorkerPool keeps its threads and runs one
// body over contiguous index blocks (short, repeated jobs: one step of a batch of environments).
// Both carry the first exception a body threw back to the caller.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <sys/types.h>

namespace cipg {

/// Runs `body` on `threads` threads (at least 1) and joins them. If a body throws, `on_failure`
/// (if given) is called once so the others can stop early, and the first exception is rethrown
/// after every thread has joined.
void run_workers(int threads, const std::function<void()>& body, const std::function<void()>& on_failure = {});

/// A fixed set of helper threads that run one body over contiguous index blocks; the calling
/// thread runs the first block. Nothing is allocated per run. Block t of n items over T threads is
/// [n t / T, n (t + 1) / T). In a child process forked after the helpers started they do not
/// exist: run() does every block in the calling thread (the same results, the blocks being
/// independent) and the destructor leaves them alone.
class WorkerPool {
 public:
  /// Starts threads - 1 helper threads (threads >= 1; std::invalid_argument otherwise).
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Calls body(begin, end) on blocks covering [0, n), one block per thread, and waits for all;
  /// rethrows the first exception a block threw. Not reentrant: one run at a time.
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

}  // namespace cipg
