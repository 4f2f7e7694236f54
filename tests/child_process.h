#pragma once
// A test body run in a forked child with a deadline: a hang (an endless loop, a deadlock after
// fork) is killed instead of hanging the test binary.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <thread>

namespace cipg::testing {

/// Runs `body` in a forked child: its exit code (128 + the signal if a signal ended it), or -1 if
/// it had not ended after `seconds` (it is then killed with SIGKILL).
inline int run_in_child(double seconds, const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) _exit(body());
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace cipg::testing
