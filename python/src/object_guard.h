#pragma once
// One Python object used from two threads. A bound object whose methods release the GIL (the
// vector environment's reset and step, a critic's update_batch) would otherwise be entered by a
// second Python thread while the first is still inside it: a data race on its buffers, engines
// and matrices (segfaults, hangs, Box2D and Bullet assertions). Each such object holds an
// ObjectGuard and every method that touches its state holds the guard for its whole call, so
// calls on one object from several threads run one after another (separate objects per thread
// still run in parallel). Waiting for the guard never holds the GIL, and the holder never waits
// for the guard, so the GIL and the guard cannot deadlock. In a child process forked while
// another thread held the guard, the guard starts unlocked (its holder does not exist there).

#include <pthread.h>
#include <pybind11/pybind11.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <new>

namespace cipg::python {

/// This process's id without a system call per use (getpid is one: about 1 us a call on this
/// project's VM, a third of a 1024-car VectorEnv step): read once, and again in every forked child.
inline pid_t process_id() {
  static std::atomic<pid_t> pid{::getpid()};
  static const bool registered = [] {
    pthread_atfork(nullptr, nullptr, [] { pid.store(::getpid(), std::memory_order_relaxed); });
    return true;
  }();
  (void)registered;
  return pid.load(std::memory_order_relaxed);
}

/// Serialises the method calls of one bound object across Python threads.
class ObjectGuard {
 public:
  ObjectGuard() = default;
  /// A moved or copied object gets a guard of its own (a guard is never moved while held).
  ObjectGuard(const ObjectGuard&) noexcept {}
  ObjectGuard& operator=(const ObjectGuard&) noexcept { return *this; }

  /// Call with the GIL held, first thing in a method: returns at once if no other thread is inside
  /// a method of the object, else releases the GIL while it waits. Held until the lock is destroyed.
  [[nodiscard]] std::unique_lock<std::mutex> hold() {
    if (pid_ != process_id()) {  // forked: a holder in the parent does not exist here
      new (&mutex_) std::mutex();
      pid_ = process_id();
    }
    std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) {
      pybind11::gil_scoped_release release;
      lock.lock();
    }
    return lock;
  }

 private:
  std::mutex mutex_;
  pid_t pid_ = process_id();
};

}  // namespace cipg::python
