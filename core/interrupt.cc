#include "core/interrupt.h"

#include <csignal>
#include <cstring>
#include <fstream>
#include <string>

namespace cipg {
namespace detail {
std::atomic<bool> g_interrupt_requested{false};
}  // namespace detail

namespace {
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler records the signal lock-free");
std::atomic<int> g_signal{0};      // the first signal received, 0 for none
std::atomic<int> g_sender{0};      // its sender's pid (si_pid), 0 when the kernel or a terminal sent it
std::atomic<bool> g_requested{false};  // request_interrupt() was called before any signal

extern "C" void on_interrupt_signal(int signo, siginfo_t* info, void*) {
  int none = 0;
  if (g_signal.compare_exchange_strong(none, signo, std::memory_order_relaxed))
    g_sender.store(info != nullptr && info->si_code == SI_USER ? static_cast<int>(info->si_pid) : 0,
                   std::memory_order_relaxed);
  detail::g_interrupt_requested.store(true, std::memory_order_relaxed);
}

std::string process_name(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}
}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_sigaction = on_interrupt_signal;
  sa.sa_flags = SA_SIGINFO;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void request_interrupt() {
  if (!detail::g_interrupt_requested.exchange(true) && g_signal.load() == 0) g_requested.store(true);
}

std::string interrupt_cause() {
  const int signo = g_signal.load();
  if (signo == 0) return g_requested.load() ? "a stop requested by the program" : "";
  std::string cause = signo == SIGINT ? "SIGINT" : signo == SIGTERM ? "SIGTERM" : "signal " + std::to_string(signo);
  const int pid = g_sender.load();
  if (pid > 0) {
    cause += " from process " + std::to_string(pid);
    const std::string name = process_name(pid);
    if (!name.empty()) cause += " (" + name + ")";
  }
  return cause;
}

}  // namespace cipg
