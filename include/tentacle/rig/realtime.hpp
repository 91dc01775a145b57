#pragma once
/// \file realtime.hpp
/// What a fixed-rate loop needs from the operating system (POSIX/Linux): the monotonic clock, absolute-deadline
/// sleeps, and the real-time setup (memory locked, SCHED_FIFO) with a clear account of what was refused.

#include <cstdint>
#include <string>
#include <vector>

namespace tentacle::rig {

/// CLOCK_MONOTONIC now, ns.
std::int64_t monotonic_ns() noexcept;
/// Sleeps until CLOCK_MONOTONIC reaches deadline_ns (clock_nanosleep with TIMER_ABSTIME, resumed after
/// signals unless `interrupted` is given and becomes true). Returns at once when the deadline has passed.
void sleep_until_ns(std::int64_t deadline_ns, const volatile bool* interrupted = nullptr) noexcept;

/// The result of asking for real-time scheduling.
struct RealtimeSetup {
  bool memory_locked = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  bool fifo = false;           ///< the calling thread runs SCHED_FIFO at `priority`
  int priority = 0;
  std::vector<std::string> warnings;  ///< one line per refusal, e.g. "SCHED_FIFO refused (Operation not
                                      ///< permitted): the loop runs under the normal scheduler; jitter will be
                                      ///< larger (run as root or grant CAP_SYS_NICE / rtprio in limits.conf)"
};
/// Locks memory and switches the calling thread to SCHED_FIFO at `priority` (1..99) when permitted; prefaults
/// `stack_bytes` of stack. Never fails: what is refused is reported in warnings. Under AddressSanitizer (which
/// intercepts mlockall and locks nothing) mlockall is not called and is reported refused.
RealtimeSetup enter_realtime(int priority = 80, std::size_t stack_bytes = 256 * 1024);
/// Undoes enter_realtime for the calling thread (back to SCHED_OTHER; memory unlocked).
void leave_realtime(const RealtimeSetup& s) noexcept;

}  // namespace tentacle::rig
