#include "tentacle/rig/realtime.hpp"

#include <fmt/format.h>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <ctime>

namespace tentacle::rig {

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

// The bytes of stack still free below the caller's frame (0 when the thread's stack cannot be queried).
std::size_t free_stack_bytes() noexcept {
  pthread_attr_t attr;
  if (pthread_getattr_np(pthread_self(), &attr) != 0) return 0;
  void* lo = nullptr;
  std::size_t size = 0;
  const int rc = pthread_attr_getstack(&attr, &lo, &size);
  pthread_attr_destroy(&attr);
  if (rc != 0 || lo == nullptr) return 0;
  const char here = 0;
  const auto sp = reinterpret_cast<std::uintptr_t>(&here), bottom = reinterpret_cast<std::uintptr_t>(lo);
  return sp > bottom ? static_cast<std::size_t>(sp - bottom) : 0;
}

// Touches `bytes` of stack below this frame (one write per page), so the loop's stack is mapped (and, after
// mlockall(MCL_FUTURE), locked) before the loop runs. Not inlined: the buffer is released on return.
[[gnu::noinline]] void prefault_stack(std::size_t bytes) noexcept {
  auto* buf = static_cast<volatile char*>(__builtin_alloca(bytes));
  for (std::size_t i = 0; i < bytes; i += 4096) buf[i] = 0;
  if (bytes) buf[bytes - 1] = 0;
}

}  // namespace

std::int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline_ns, const volatile bool* interrupted) noexcept {
  if (deadline_ns <= 0) return;  // CLOCK_MONOTONIC is past it (and tv_nsec must not be negative)
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  for (;;) {
    if (interrupted != nullptr && *interrupted) return;
    const int rc = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
    if (rc != EINTR) return;  // 0: the deadline is reached (at once when it had passed); anything else: cannot sleep
  }
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

RealtimeSetup enter_realtime(int priority, std::size_t stack_bytes) {
  RealtimeSetup s;
  s.priority = priority;

  // AddressSanitizer intercepts mlockall and returns 0 without locking anything (its shadow memory cannot be
  // locked): under it the call is not made and reported refused, so that memory_locked stays true to the facts
  const char* refused = nullptr;
  if (kAddressSanitizer) {
    refused = "not done under AddressSanitizer, which ignores it";
  } else if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    s.memory_locked = true;
  } else {
    refused = std::strerror(errno);
  }
  if (refused != nullptr)
    s.warnings.push_back(fmt::format(
        "mlockall(MCL_CURRENT | MCL_FUTURE) refused ({}): memory is not locked; a page fault can stall the loop "
        "(run as root or grant CAP_IPC_LOCK, or raise the locked-memory limit: `ulimit -l unlimited` / memlock "
        "in /etc/security/limits.conf)",
        refused));

  // The stack the loop will use, touched now (after mlockall, so MCL_FUTURE keeps it resident); never beyond
  // what the thread's stack has left (64 KiB kept for the calls below this frame).
  constexpr std::size_t kMargin = 64 * 1024;
  const std::size_t free_bytes = free_stack_bytes();
  std::size_t touch = stack_bytes;
  if (free_bytes < kMargin + touch) {
    touch = free_bytes > kMargin ? free_bytes - kMargin : 0;
    s.warnings.push_back(fmt::format(
        "stack prefault limited to {} of the {} bytes asked: the thread's stack has only {} bytes left "
        "(raise `ulimit -s` or create the loop thread with a larger stack)",
        touch, stack_bytes, free_bytes));
  }
  prefault_stack(touch);

  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    s.warnings.push_back(fmt::format(
        "SCHED_FIFO refused (priority {} is outside {}..{}): the loop runs under the normal scheduler; jitter "
        "will be larger (ask for a priority in {}..{})",
        priority, lo, hi, lo, hi));
  } else {
    sched_param p{};
    p.sched_priority = priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    if (err == 0) {
      s.fifo = true;
    } else {
      s.warnings.push_back(fmt::format(
          "SCHED_FIFO refused ({}): the loop runs under the normal scheduler; jitter will be larger (run as root "
          "or grant CAP_SYS_NICE (in a container: --cap-add=SYS_NICE), or allow real-time priorities: `ulimit -r "
          "{}` / rtprio {} in /etc/security/limits.conf)",
          std::strerror(err), priority, priority));
    }
  }
  return s;
}

void leave_realtime(const RealtimeSetup& s) noexcept {
  if (s.fifo) {
    sched_param p{};
    p.sched_priority = 0;
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &p);
  }
  if (s.memory_locked) munlockall();
}

}  // namespace tentacle::rig
