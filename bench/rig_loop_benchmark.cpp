// The rig runtime's fixed-rate loop on this machine: period jitter (wake time minus the absolute deadline) and
// missed deadlines (a wake later than the next deadline), under enter_realtime (SCHED_FIFO + mlockall when
// granted). A plain program: it measures a loop over wall time, not a function's cost.
// Run: ./build/bench/rig_loop_benchmark [--rate HZ]... [--seconds S] [--priority P]
//      (default: 1000 Hz then 4000 Hz, 5 s each, priority 80; Ctrl-C stops early). Release build; run as root or
//      with CAP_SYS_NICE + CAP_IPC_LOCK for the real-time numbers (the warnings say what was refused).
#include "tentacle/rig/realtime.hpp"
#include "tentacle/rig/timing_stats.hpp"

#include <fmt/format.h>

#include <signal.h>
#include <sys/utsname.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

using namespace tentacle::rig;

namespace {

volatile bool g_stop = false;
extern "C" void on_sigint(int) { g_stop = true; }

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown CPU";
}

struct LoopResult {
  TimingStats jitter;  // |wake - deadline|, ns
  std::uint64_t ticks = 0, missed = 0;
  std::uint64_t early = 0;  // wakes before their deadline (an absolute-deadline sleep never has one)
};

// `ticks` periods of `period_ns` on absolute deadlines from one period after now; no allocation or I/O inside.
void run_loop(std::int64_t period_ns, std::uint64_t ticks, LoopResult& r) {
  const std::int64_t start = monotonic_ns() + period_ns;
  for (std::uint64_t i = 0; i < ticks; ++i) {
    const std::int64_t deadline = start + static_cast<std::int64_t>(i) * period_ns;
    sleep_until_ns(deadline, &g_stop);
    if (g_stop) break;
    const std::int64_t woke = monotonic_ns();
    r.jitter.record(woke - deadline);
    if (woke < deadline) ++r.early;
    if (woke > deadline + period_ns) ++r.missed;  // later than the next deadline
    ++r.ticks;
  }
}

[[noreturn]] void usage(const std::string& error) {
  if (!error.empty()) fmt::print(stderr, "rig_loop_benchmark: {}\n", error);
  fmt::print(stderr, "usage: rig_loop_benchmark [--rate HZ]... [--seconds S] [--priority P]\n"
                     "  --rate HZ      loop rate, > 0 (repeatable; default: 1000 and 4000)\n"
                     "  --seconds S    duration of each rate, > 0 (default 5)\n"
                     "  --priority P   SCHED_FIFO priority 1..99 (default 80)\n");
  std::exit(error.empty() ? 0 : 2);
}

double positive_number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v > 0) || !std::isfinite(v))
    usage(fmt::format("{} wants a positive number, got '{}'", flag, text));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> rates;
  double seconds = 5;
  int priority = 80;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") usage("");
    if (i + 1 >= argc) usage(fmt::format("{} wants a value", a));
    if (a == "--rate") {
      rates.push_back(positive_number(a, argv[++i]));
    } else if (a == "--seconds") {
      seconds = positive_number(a, argv[++i]);
    } else if (a == "--priority") {
      priority = static_cast<int>(positive_number(a, argv[++i]));
    } else {
      usage(fmt::format("unknown option '{}'", a));
    }
  }
  if (rates.empty()) rates = {1000, 4000};

  struct sigaction sa {};
  sa.sa_handler = on_sigint;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);

  utsname un{};
  uname(&un);
  fmt::print("rig loop benchmark: fixed-rate loop on absolute deadlines (clock_nanosleep TIMER_ABSTIME, CLOCK_MONOTONIC)\n");
  fmt::print("machine: {}, {} CPUs online, {} {}\n", cpu_model(), sysconf(_SC_NPROCESSORS_ONLN), un.sysname, un.release);

  // the results are allocated before the loop (and before mlockall, which then keeps them resident)
  std::vector<std::unique_ptr<LoopResult>> results;
  for (std::size_t i = 0; i < rates.size(); ++i) results.push_back(std::make_unique<LoopResult>());

  const RealtimeSetup rt = enter_realtime(priority);
  fmt::print("real-time: SCHED_FIFO {}, mlockall {}\n",
             rt.fifo ? fmt::format("granted (priority {})", rt.priority) : std::string("refused"),
             rt.memory_locked ? "granted" : "refused");
  for (const std::string& w : rt.warnings) fmt::print("warning: {}\n", w);
  std::fflush(stdout);

  int status = 0;
  for (std::size_t k = 0; k < rates.size() && !g_stop; ++k) {
    const double rate = rates[k];
    const auto period = static_cast<std::int64_t>(std::llround(1e9 / rate));
    const auto ticks = static_cast<std::uint64_t>(std::llround(seconds * rate));
    LoopResult& r = *results[k];
    run_loop(period, ticks, r);
    const TimingStats& j = r.jitter;
    fmt::print("rate {:g} Hz (period {:.1f} us), {:g} s: {} ticks; jitter p50 {:.1f} us, p99 {:.1f} us, p99.9 {:.1f} us, "
               "max {:.1f} us, mean {:.1f} us; missed deadlines {} ({:.3f} %)\n",
               rate, period / 1e3, seconds, r.ticks, j.quantile(0.5) / 1e3, j.quantile(0.99) / 1e3,
               j.quantile(0.999) / 1e3, static_cast<double>(j.max()) / 1e3, j.mean() / 1e3, r.missed,
               r.ticks ? 100.0 * static_cast<double>(r.missed) / static_cast<double>(r.ticks) : 0.0);
    if (r.early) {  // cannot happen with an absolute-deadline sleep: a broken clock or sleep
      fmt::print("error: {} wakes before their deadline\n", r.early);
      status = 1;
    }
    std::fflush(stdout);
  }
  leave_realtime(rt);
  if (g_stop) fmt::print("interrupted\n");
  return status;
}
