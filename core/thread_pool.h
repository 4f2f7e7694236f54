#pragma once
// The one thread pool of the suite: a fixed number of workers running one body, with the first
// exception carried back to the caller.

#include <functional>

namespace cipg {

/// Runs `body` on `threads` threads (at least 1) and joins them. If a body throws, `on_failure`
/// (if given) is called once so the others can stop early, and the first exception is rethrown
/// after every thread has joined.
void run_workers(int threads, const std::function<void()>& body, const std::function<void()>& on_failure = {});

}  // namespace cipg
