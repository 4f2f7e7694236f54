#include "core/interrupt.h"

#include <csignal>

namespace cipg {
namespace detail {
std::atomic<bool> g_interrupt_requested{false};
}  // namespace detail

namespace {
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");
extern "C" void on_interrupt_signal(int) { detail::g_interrupt_requested.store(true, std::memory_order_relaxed); }
}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

void request_interrupt() { detail::g_interrupt_requested.store(true); }

}  // namespace cipg
