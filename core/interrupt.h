#pragma once
// The process-wide stop request: SIGINT and SIGTERM set one flag, and every long loop (training
// samples, evaluation episodes, Fig. 2 samples, rendered frames, the run pool) polls it, so an
// interrupt is honoured within a bounded time wherever it lands (docs/determinism.md gives the
// measured worst case). Polling is a relaxed atomic load: it allocates nothing and changes no
// result, so the hot loops stay bit-identical.

#include <atomic>
#include <stdexcept>
#include <string>

namespace cipg {

namespace detail {
extern std::atomic<bool> g_interrupt_requested;
}  // namespace detail

/// Installs SIGINT and SIGTERM handlers that request a clean stop.
void install_interrupt_handlers();
/// True once SIGINT or SIGTERM was received (or request_interrupt() called). Cheap enough for hot
/// loops (a relaxed load); poll it every ~1000 iterations.
inline bool interrupt_requested() { return detail::g_interrupt_requested.load(std::memory_order_relaxed); }
/// Requests a clean stop (as a signal would).
void request_interrupt();
/// What requested the stop, for messages: e.g. "SIGTERM from process 4242 (ctest)", "SIGINT",
/// "a stop requested by the program"; "" when no stop was requested.
std::string interrupt_cause();

/// For the loops inside one control step (physics substeps, up to 1e6 of them): true when substep
/// `i` should not run because a stop was requested; loads the flag at i = 0 and every 1024
/// substeps, so after an interrupt a step costs at most 1024 substeps and the caller's own poll
/// (every 1024 samples or steps) comes within a bounded time. The cut step belongs to a run the
/// engine abandons (never recorded), so no result sees it.
inline bool substep_interrupted(long long i) { return (i & 1023) == 0 && interrupt_requested(); }

/// Polls interrupt_requested() every `Period` calls (a power of two) of poll(): for loops whose
/// body is too cheap to load the flag every time.
template <unsigned Period = 1024>
struct InterruptPoll {
  static_assert((Period & (Period - 1)) == 0, "Period must be a power of two");
  unsigned count = 0;
  bool poll() { return (++count & (Period - 1)) == 0 && interrupt_requested(); }
};

/// Thrown by a phase that was interrupted and has no partial result to return (Fig. 2); callers
/// that own a STATUS file turn it into STATUS "incomplete" and exit code 130.
class Interrupted : public std::runtime_error {
 public:
  Interrupted() : std::runtime_error("interrupted") {}
};

}  // namespace cipg
