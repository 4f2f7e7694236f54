#include "core/thread_pool.h"

#include <algorithm>
#include <exception>
#include <mutex>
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
