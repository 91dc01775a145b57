#include "tentacle/sweep/sweep_pool.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>
#if defined(__linux__)
#include <sys/prctl.h>
#endif

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <iostream>
#include <set>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/io/output_error.hpp"
#include "tentacle/sweep/task_runner.hpp"

namespace tentacle::sweep {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

/// TENTACLE_SWEEP_CRASH_TASKS="3,17": the tasks a worker aborts on (the crash path's test hook).
std::set<std::size_t> crash_tasks() {
  std::set<std::size_t> out;
  const char* s = std::getenv("TENTACLE_SWEEP_CRASH_TASKS");
  if (s == nullptr) return out;
  std::string text(s), item;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == ',') {
      if (!item.empty()) {
        char* end = nullptr;
        const unsigned long long v = std::strtoull(item.c_str(), &end, 10);
        if (end != nullptr && *end == '\0') out.insert(static_cast<std::size_t>(v));
      }
      item.clear();
    } else if (text[i] != ' ') item += text[i];
  }
  return out;
}

bool send_all(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::send(fd, p, n, MSG_NOSIGNAL);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool recv_all(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::recv(fd, p, n, 0);
    if (r < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    if (r == 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// A result frame, worker -> parent: u64 task, f64 wall seconds, u32 status length, u32 line length, status, line.
struct FrameHead {
  std::uint64_t task;
  double wall;
  std::uint32_t status_len, line_len;
};

/// The worker's loop: a task index in (u64), its result out; EOF ends it. Never returns.
[[noreturn]] void worker_main(int fd, const SweepPlan& plan, const SweepOptions& options,
                              const std::set<std::size_t>& crash) {
  // the parent decides on stops: a terminal's SIGINT (or a scheduler's SIGTERM) reaches the whole process group, and
  // the running task is to finish and be recorded; a parent that dies takes its workers with it (PDEATHSIG)
  ::signal(SIGINT, SIG_IGN);
  ::signal(SIGTERM, SIG_IGN);
  ::signal(SIGPIPE, SIG_DFL);
  for (;;) {
    std::uint64_t task = 0;
    if (!recv_all(fd, &task, sizeof task)) ::_exit(0);
    if (crash.count(static_cast<std::size_t>(task)) > 0) {
      ::signal(SIGABRT, SIG_DFL);
      std::abort();
    }
    std::string frame;
    try {
      TaskOptions topts;
      if (options.keep_runs)
        topts.run_dir = (fs::path(options.out_dir) / "runs" / ("task-" + std::to_string(task))).string();
      const TaskResult r = run_task(plan, static_cast<std::size_t>(task), topts);
      const std::string line = csv_line(r.cells);
      const FrameHead h{task, r.wall_seconds, static_cast<std::uint32_t>(r.status.size()),
                        static_cast<std::uint32_t>(line.size())};
      frame.assign(reinterpret_cast<const char*>(&h), sizeof h);
      frame += r.status;
      frame += line;
    } catch (...) {
      // never unwind into the parent's frames (its main, its atexit handlers): the task is recorded as crashed
      ::_exit(70);
    }
    if (!send_all(fd, frame.data(), frame.size())) ::_exit(0);  // the parent is gone
  }
}

struct Worker {
  pid_t pid = -1;
  int fd = -1;
  bool busy = false;
  std::size_t task = 0;
  std::string in;  // bytes of a partly received frame
};

std::string signal_text(int sig) {
  const char* d = ::strsignal(sig);
  return "signal " + std::to_string(sig) + " (" + (d != nullptr ? d : "unknown") + ")";
}

std::string death_text(int status) {
  if (WIFSIGNALED(status)) return "worker killed by " + signal_text(WTERMSIG(status));
  if (WIFEXITED(status)) return "worker exited with code " + std::to_string(WEXITSTATUS(status)) + " during the task";
  return "worker died";
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

class Pool {
 public:
  Pool(const SweepPlan& plan, const SweepOptions& options, std::vector<int> keep_closed)
      : plan_(plan), options_(options), crash_(crash_tasks()), parent_fds_(std::move(keep_closed)) {}
  ~Pool() {
    for (auto& w : workers_) {
      if (w.fd >= 0) ::close(w.fd);
      if (w.pid > 0) {
        ::kill(w.pid, SIGKILL);
        ::waitpid(w.pid, nullptr, 0);
      }
    }
  }
  Pool(const Pool&) = delete;
  Pool& operator=(const Pool&) = delete;

  /// Starts a worker into slot `i`.
  void spawn(std::size_t i) {
    if (workers_.size() <= i) workers_.resize(i + 1);
    int sv[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
      throw OutputError(std::string("cannot start a sweep worker (socketpair): ") + std::strerror(errno));
    // nothing buffered may be written twice (by the parent and again by a child)
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) {
      const int err = errno;
      ::close(sv[0]);
      ::close(sv[1]);
      throw OutputError(std::string("cannot start a sweep worker (fork): ") + std::strerror(err));
    }
    if (pid == 0) {
#if defined(__linux__)
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a parent killed (a second SIGINT) takes its workers with it
#endif
      if (::getppid() != parent) ::_exit(0);
      ::close(sv[0]);
      for (const auto& w : workers_)
        if (w.fd >= 0) ::close(w.fd);
      for (const int fd : parent_fds_) ::close(fd);
      worker_main(sv[1], plan_, options_, crash_);
    }
    ::close(sv[1]);
    Worker& w = workers_[i];
    w = Worker{};
    w.pid = pid;
    w.fd = sv[0];
  }

  std::vector<Worker>& workers() { return workers_; }

  /// Hands `task` to worker i.
  bool give(std::size_t i, std::size_t task) {
    Worker& w = workers_[i];
    const std::uint64_t t = task;
    if (!send_all(w.fd, &t, sizeof t)) return false;
    w.busy = true;
    w.task = task;
    return true;
  }

  /// Reaps worker i after its socket closed; returns why it died (its wait status).
  int reap(std::size_t i) {
    Worker& w = workers_[i];
    int status = 0;
    if (w.fd >= 0) ::close(w.fd);
    w.fd = -1;
    while (::waitpid(w.pid, &status, 0) < 0 && errno == EINTR) {
    }
    w.pid = -1;
    return status;
  }

  /// Closes every idle worker's socket (it exits) and reaps it.
  void retire_idle() {
    for (std::size_t i = 0; i < workers_.size(); ++i)
      if (workers_[i].pid > 0 && !workers_[i].busy) reap(i);
  }

 private:
  const SweepPlan& plan_;
  const SweepOptions& options_;
  std::set<std::size_t> crash_;
  std::vector<int> parent_fds_;
  std::vector<Worker> workers_;
};

}  // namespace

SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& options, std::ostream& log) {
  const auto t0 = Clock::now();
  {
    Diagnostics diags;
    if (options.jobs < 1) diags.add("--jobs", std::to_string(options.jobs), "must be >= 1");
    if (options.shard.count < 1 || options.shard.index >= options.shard.count)
      diags.add("--shard", std::to_string(options.shard.index) + "/" + std::to_string(options.shard.count),
                "must be i/n with 0 <= i < n");
    if (!diags.ok()) throw InputError(diags);
  }
  prepare_directory(options.out_dir, plan);
  Journal journal(options.out_dir, plan, options.shard);

  SweepOutcome out;
  const std::vector<std::size_t> mine = shard_tasks(plan.n_tasks, options.shard);
  out.shard_tasks = mine.size();
  std::deque<std::size_t> todo;
  for (const std::size_t t : mine) {
    const auto it = journal.done().find(t);
    if (it != journal.done().end() && it->second != "crashed") ++out.skipped;
    else todo.push_back(t);
  }
  if (options.keep_runs) {
    std::error_code ec;
    fs::create_directories(fs::path(options.out_dir) / "runs", ec);
    if (ec) throw OutputError("cannot create " + (fs::path(options.out_dir) / "runs").string() + ": " + ec.message());
  }

  const auto stopping = [&] { return options.stop != nullptr && options.stop->load(); };
  const std::size_t total = todo.size();
  std::size_t done_now = 0, failed_now = 0;
  auto last_progress = Clock::now();
  bool progress_printed = false;
  const auto progress = [&](bool force) {
    if (!options.progress) return;
    const auto now = Clock::now();
    if (!force && now - last_progress < std::chrono::milliseconds(500)) return;
    last_progress = now;
    const double wall = std::chrono::duration<double>(now - t0).count();
    const double rate = wall > 0 ? static_cast<double>(done_now) / wall : 0.0;
    const double left = rate > 0 ? static_cast<double>(total - done_now) / rate : -1.0;
    log << fmt::format("\rtentacle sweep: {}/{} tasks, {} failed, {:.1f} tasks/s, {} left   ",
                       out.skipped + done_now, out.shard_tasks, failed_now, rate, clock_text(left))
        << std::flush;
    progress_printed = true;
  };

  const auto record = [&](const TaskResult& r) {
    journal.append(r);
    ++out.ran;
    ++done_now;
    if (r.status == "crashed") ++out.crashed;
    if (!r.finished()) {
      ++out.not_finished;
      ++failed_now;
    }
  };

  if (!todo.empty() && !stopping()) {
    const std::size_t n_workers = std::min<std::size_t>(static_cast<std::size_t>(options.jobs), todo.size());
    Pool pool(plan, options, {});
    for (std::size_t i = 0; i < n_workers; ++i) pool.spawn(i);
    auto& ws = pool.workers();
    std::vector<pollfd> fds;
    std::vector<std::size_t> slot;
    for (;;) {
      // hand out work
      if (!stopping()) {
        for (std::size_t i = 0; i < ws.size() && !todo.empty(); ++i) {
          if (ws[i].pid < 0) pool.spawn(i);  // a worker lost while idle
          if (ws[i].busy) continue;
          const std::size_t task = todo.front();
          if (pool.give(i, task)) todo.pop_front();
          else {
            const int st = pool.reap(i);  // it died before taking the task: a new one takes it
            (void)st;
            pool.spawn(i);
          }
        }
      }
      if (todo.empty() || stopping()) pool.retire_idle();
      fds.clear();
      slot.clear();
      for (std::size_t i = 0; i < ws.size(); ++i)
        if (ws[i].pid > 0 && ws[i].busy) {
          fds.push_back({ws[i].fd, POLLIN, 0});
          slot.push_back(i);
        }
      if (fds.empty()) break;  // nothing running: all done, or stopped
      const int n = ::poll(fds.data(), fds.size(), 250);
      if (n < 0 && errno != EINTR) throw OutputError(std::string("sweep: poll failed: ") + std::strerror(errno));
      for (std::size_t k = 0; n > 0 && k < fds.size(); ++k) {
        if (fds[k].revents == 0) continue;
        Worker& w = ws[slot[k]];
        char buf[65536];
        const ssize_t r = ::recv(w.fd, buf, sizeof buf, 0);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) {
          // the worker died on its task: a result ("crashed"), and a new worker if there is work left
          const std::size_t task = w.task;
          const int status = pool.reap(slot[k]);
          // killed from outside while the sweep stops: not a crash of the task, which stays undone
          const bool stopped = stopping() && WIFSIGNALED(status) &&
                               (WTERMSIG(status) == SIGKILL || WTERMSIG(status) == SIGTERM ||
                                WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGHUP);
          if (!stopped) record(crashed_result(plan, task, death_text(status)));
          if (!todo.empty() && !stopping()) pool.spawn(slot[k]);
          continue;
        }
        w.in.append(buf, static_cast<std::size_t>(r));
        while (w.in.size() >= sizeof(FrameHead)) {
          FrameHead h;
          std::memcpy(&h, w.in.data(), sizeof h);
          const std::size_t len = sizeof h + h.status_len + h.line_len;
          if (w.in.size() < len) break;
          TaskResult res;
          res.index = static_cast<std::size_t>(h.task);
          res.wall_seconds = h.wall;
          res.status = w.in.substr(sizeof h, h.status_len);
          parse_csv_line(std::string_view(w.in).substr(sizeof h + h.status_len, h.line_len), res.cells);
          w.in.erase(0, len);
          w.busy = false;
          record(res);
        }
      }
      progress(false);
    }
  }
  if (progress_printed) {
    progress(true);
    log << "\n";
  }
  out.interrupted = out.skipped + done_now < out.shard_tasks;
  if (!out.interrupted) {
    Diagnostics diags;
    const MergeOutcome m = merge_results(options.out_dir, diags);
    out.merged = m.written;
    if (!diags.ok()) log << "tentacle sweep: results.csv not written:\n" << diags.to_string();
  }
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace tentacle::sweep
