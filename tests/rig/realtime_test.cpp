// The real-time layer: CLOCK_MONOTONIC, absolute-deadline sleeps (early wakes never; signals resumed unless the
// interrupt flag is set), and enter_realtime's account of what was granted and refused. The machine is shared:
// wake-ups are checked for "not before the deadline" and only loosely (50 ms) for lateness.
#include "tentacle/rig/realtime.hpp"

#include <gtest/gtest.h>

#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

namespace tentacle::rig {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kLateSlack = 50 * kMs;  // a shared machine: no tight upper bound on a wake-up

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

bool mentions(const RealtimeSetup& s, const std::string& what) {
  return std::any_of(s.warnings.begin(), s.warnings.end(),
                     [&](const std::string& w) { return w.find(what) != std::string::npos; });
}

// VmLck of this process, kB (/proc/self/status); -1 when absent.
long locked_kb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmLck:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

TEST(Realtime, MonotonicClockIsMonotoneAndIsClockMonotonic) {
  std::int64_t prev = monotonic_ns();
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t t = monotonic_ns();
    ASSERT_GE(t, prev) << i;
    prev = t;
  }
  // std::chrono::steady_clock is CLOCK_MONOTONIC on Linux: the same time base
  const std::int64_t a = steady_ns(), t = monotonic_ns(), b = steady_ns();
  EXPECT_LE(a, t);
  EXPECT_LE(t, b);
  // and it advances with a sleep
  const std::int64_t before = monotonic_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_GE(monotonic_ns() - before, 5 * kMs);
}

TEST(Realtime, SleepUntilWakesAtOrAfterTheDeadline) {
  for (const std::int64_t delay : {1 * kMs / 10, 1 * kMs, 3 * kMs, 20 * kMs}) {
    const std::int64_t deadline = monotonic_ns() + delay;
    sleep_until_ns(deadline);
    const std::int64_t woke = monotonic_ns();
    EXPECT_GE(woke, deadline) << "delay " << delay << " ns: woke early";
    EXPECT_LT(woke - deadline, kLateSlack) << "delay " << delay << " ns";
  }
  // a fixed-rate schedule of absolute deadlines: no wake before its deadline
  const std::int64_t period = kMs, start = monotonic_ns() + period;
  for (int i = 0; i < 50; ++i) {
    const std::int64_t deadline = start + i * period;
    sleep_until_ns(deadline);
    ASSERT_GE(monotonic_ns(), deadline) << i;
  }
}

TEST(Realtime, SleepUntilAPastDeadlineReturnsAtOnce) {
  const std::int64_t now = monotonic_ns();
  for (const std::int64_t deadline : {now - 1, now - 1000 * kMs, std::int64_t{0}, std::int64_t{-5}}) {
    const std::int64_t t0 = monotonic_ns();
    sleep_until_ns(deadline);
    EXPECT_LT(monotonic_ns() - t0, kLateSlack) << deadline;
  }
}

volatile bool g_interrupted = false;
std::atomic<int> g_signals{0};
extern "C" void on_sigusr1(int) {
  g_signals.fetch_add(1);
  g_interrupted = true;
}

// Sends SIGUSR1 to `target` after `after_ms`, from another thread.
std::thread signal_later(pthread_t target, int after_ms) {
  return std::thread([target, after_ms] {
    std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
    pthread_kill(target, SIGUSR1);
  });
}

class SleepSignals : public ::testing::Test {
 protected:
  void SetUp() override {
    struct sigaction sa {};
    sa.sa_handler = on_sigusr1;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: clock_nanosleep returns EINTR
    ASSERT_EQ(sigaction(SIGUSR1, &sa, &old_), 0);
    g_interrupted = false;
    g_signals = 0;
  }
  void TearDown() override { sigaction(SIGUSR1, &old_, nullptr); }
  struct sigaction old_ {};
};

TEST_F(SleepSignals, ASignalDoesNotEndTheSleepWithoutTheFlag) {
  const std::int64_t deadline = monotonic_ns() + 200 * kMs;
  std::thread t = signal_later(pthread_self(), 20);
  sleep_until_ns(deadline);  // no flag: resumed after the signal
  const std::int64_t woke = monotonic_ns();
  t.join();
  EXPECT_EQ(g_signals.load(), 1);
  EXPECT_GE(woke, deadline);
}

TEST_F(SleepSignals, ASignalDoesNotEndTheSleepWhileTheFlagIsFalse) {
  volatile bool stay = false;
  const std::int64_t deadline = monotonic_ns() + 200 * kMs;
  std::thread t = signal_later(pthread_self(), 20);
  sleep_until_ns(deadline, &stay);
  const std::int64_t woke = monotonic_ns();
  t.join();
  EXPECT_EQ(g_signals.load(), 1);
  EXPECT_GE(woke, deadline);
}

TEST_F(SleepSignals, TheFlagSetBySignalEndsTheSleep) {
  const std::int64_t start = monotonic_ns(), deadline = start + 10'000 * kMs;  // 10 s: far beyond the signal
  std::thread t = signal_later(pthread_self(), 20);
  sleep_until_ns(deadline, &g_interrupted);
  const std::int64_t woke = monotonic_ns();
  t.join();
  EXPECT_EQ(g_signals.load(), 1);
  EXPECT_TRUE(g_interrupted);
  EXPECT_LT(woke, deadline);
  EXPECT_GE(woke - start, 20 * kMs);  // not before the signal
}

TEST_F(SleepSignals, AFlagAlreadySetReturnsAtOnce) {
  volatile bool stop = true;
  const std::int64_t t0 = monotonic_ns();
  sleep_until_ns(t0 + 10'000 * kMs, &stop);
  EXPECT_LT(monotonic_ns() - t0, kLateSlack);
}

// What enter_realtime reports is what it did: a refusal is a warning naming the call, a grant leaves none.
void expect_consistent(const RealtimeSetup& s, int priority) {
  EXPECT_EQ(s.priority, priority);
  EXPECT_EQ(!s.memory_locked, mentions(s, "mlockall")) << ::testing::PrintToString(s.warnings);
  EXPECT_EQ(!s.fifo, mentions(s, "SCHED_FIFO")) << ::testing::PrintToString(s.warnings);
  for (const std::string& w : s.warnings) {
    EXPECT_FALSE(w.empty());
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;  // one line each
    EXPECT_NE(w.find("refused ("), std::string::npos) << w;  // with the reason
  }
}

TEST(Realtime, EnterRealtimeReportsWhatItWasGranted) {
  RealtimeSetup s;
  ASSERT_NO_THROW(s = enter_realtime(10));
  expect_consistent(s, 10);
  EXPECT_EQ(s.warnings.empty(), s.memory_locked && s.fifo) << ::testing::PrintToString(s.warnings);
  if (!s.fifo) {
    EXPECT_TRUE(mentions(s, "CAP_SYS_NICE"));
    EXPECT_TRUE(mentions(s, "ulimit -r"));
    EXPECT_TRUE(mentions(s, "rtprio"));
  }
  if (!s.memory_locked) {
    EXPECT_TRUE(mentions(s, "CAP_IPC_LOCK"));
    EXPECT_TRUE(mentions(s, "memlock"));
  }
  // the scheduler and the locked memory are as reported
  int policy = -1;
  sched_param p{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
  EXPECT_EQ(policy == SCHED_FIFO, s.fifo);
  if (s.fifo) EXPECT_EQ(p.sched_priority, 10);
  if (s.memory_locked) EXPECT_GT(locked_kb(), 0);

  // the loop code runs as usual meanwhile
  const std::int64_t deadline = monotonic_ns() + kMs;
  sleep_until_ns(deadline);
  EXPECT_GE(monotonic_ns(), deadline);

  leave_realtime(s);
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
  EXPECT_EQ(policy, SCHED_OTHER);
  EXPECT_EQ(locked_kb(), 0);
  leave_realtime(s);  // twice is harmless
  EXPECT_EQ(locked_kb(), 0);
}

// Takes from this process what real-time needs (CAP_IPC_LOCK, CAP_SYS_NICE; the memlock and rtprio limits to 0),
// as for an ordinary user: the refusals are then certain, whoever runs the tests. false when that fails.
bool drop_realtime_permissions() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2]{};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  for (const int cap : {CAP_IPC_LOCK, CAP_SYS_NICE}) {
    const auto bit = 1u << (cap % 32);
    data[cap / 32].effective &= ~bit;
    data[cap / 32].permitted &= ~bit;
    data[cap / 32].inheritable &= ~bit;
  }
  if (syscall(SYS_capset, &header, data) != 0) return false;
  const rlimit zero{0, 0};
  return setrlimit(RLIMIT_MEMLOCK, &zero) == 0 && setrlimit(RLIMIT_RTPRIO, &zero) == 0;
}

// In a child process without those permissions: both refused, each with one warning line naming the call, its
// reason and what to do; nothing is thrown and the thread keeps running under the normal scheduler.
void enter_realtime_without_permissions() {
  if (!drop_realtime_permissions()) {
    std::fprintf(stderr, "could not drop the permissions\n");
    std::_Exit(2);
  }
  RealtimeSetup s;
  try {
    s = enter_realtime(80);
  } catch (...) {
    std::_Exit(3);
  }
  for (const std::string& w : s.warnings) std::fprintf(stderr, "%s\n", w.c_str());
  int policy = -1;
  sched_param p{};
  const bool ok = !s.memory_locked && !s.fifo && s.warnings.size() == 2 && mentions(s, "mlockall") &&
                  mentions(s, "CAP_IPC_LOCK") && mentions(s, "SCHED_FIFO refused (") && mentions(s, "CAP_SYS_NICE") &&
                  mentions(s, "ulimit -r") && mentions(s, "rtprio") && locked_kb() == 0 &&
                  pthread_getschedparam(pthread_self(), &policy, &p) == 0 && policy == SCHED_OTHER;
  leave_realtime(s);
  std::_Exit(ok ? 0 : 1);
}

TEST(Realtime, WithoutPermissionsBothAreRefusedWithWarnings) {
  EXPECT_EXIT(enter_realtime_without_permissions(), ::testing::ExitedWithCode(0),
              "mlockall\\(MCL_CURRENT \\| MCL_FUTURE\\) refused \\([^)]+\\): memory is not locked");
  EXPECT_EXIT(enter_realtime_without_permissions(), ::testing::ExitedWithCode(0),
              "SCHED_FIFO refused \\(Operation not permitted\\): the loop runs under the normal scheduler");
}

TEST(Realtime, EnterRealtimeOnAnotherThreadLeavesThisOneAlone) {
  RealtimeSetup s;
  std::thread t([&] {
    s = enter_realtime(5, 64 * 1024);
    leave_realtime(s);
  });
  t.join();
  expect_consistent(s, 5);
  int policy = -1;
  sched_param p{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
  EXPECT_EQ(policy, SCHED_OTHER);
  EXPECT_EQ(locked_kb(), 0);
}

TEST(Realtime, AnInvalidPriorityIsRefusedWithAWarning) {
  for (const int priority : {0, -3, 100}) {
    RealtimeSetup s;
    ASSERT_NO_THROW(s = enter_realtime(priority));
    EXPECT_FALSE(s.fifo);
    expect_consistent(s, priority);
    EXPECT_TRUE(mentions(s, "SCHED_FIFO refused (priority " + std::to_string(priority) + " is outside 1..99)"))
        << ::testing::PrintToString(s.warnings);
    int policy = -1;
    sched_param p{};
    ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &p), 0);
    EXPECT_EQ(policy, SCHED_OTHER);
    leave_realtime(s);
  }
}

TEST(Realtime, AStackPrefaultLargerThanTheStackIsLimitedWithAWarning) {
  RealtimeSetup s;
  std::thread t([&] { s = enter_realtime(10, std::size_t{1} << 36); });  // 64 GiB: more than any thread stack
  t.join();
  EXPECT_TRUE(mentions(s, "stack prefault limited")) << ::testing::PrintToString(s.warnings);
  EXPECT_FALSE(s.warnings.empty());
  EXPECT_EQ(!s.memory_locked, mentions(s, "mlockall"));
  leave_realtime(s);
  EXPECT_EQ(locked_kb(), 0);
}

}  // namespace
}  // namespace tentacle::rig
