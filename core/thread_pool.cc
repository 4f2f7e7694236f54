#include "core/thread_pool.h"

#include <unistd.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace cipg {

void run_workers(int threads, const std::function<void()>& body, const std::function<void()>& on_failure) {
  std::mutex lock;
  std::exception_ptr failure;
  auto worker = [&] {
    try {
      body();
    } catch (...) {
      bool first = false;
      {
        std::lock_guard<std::mutex> g(lock);
        first = !failure;
        if (first) failure = std::current_exception();
      }
      if (first && on_failure) on_failure();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace cipg

namespace cipg {

WorkerPool::WorkerPool(int threads) : pid_(::getpid()) {
  if (threads < 1) throw std::invalid_argument("WorkerPool: threads must be >= 1");
  for (int t = 1; t < threads; ++t) helpers_.emplace_back([this, t] { helper(t); });
}

WorkerPool::~WorkerPool() {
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

void WorkerPool::run_block(int index) {
  const long long n = n_, t = threads();
  const int begin = static_cast<int>(n * index / t), end = static_cast<int>(n * (index + 1) / t);
  if (begin < end) (*body_)(begin, end);
}

void WorkerPool::helper(int index) {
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

void WorkerPool::run(int n, const std::function<void(int, int)>& body) {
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

}  // namespace cipg
