// Whole-process cost of `tentacle run --quiet` against the in-process run (issue 7, "Performance the layers
// must keep"): the default scenario (Sequence 1, N = 96, 4 s, dt = 1 ms).
//
//   bare step loop     compile outside the timing; make_data + step() to the end (BM_DefaultScenario4s)
//   run() loop         the same through sim::run() without observers (warnings and metrics at every step)
//   run() + writer     make_data + run() with the run-directory writer (timeseries.csv, shapes.csv, summary.json)
//   compile            compile() of the validated spec
//   run_to_directory   in the process: compile + resolved.yaml + run() + writer
//   tentacle run       the real CLI as a child process (posix_spawn + waitpid): exec, YAML, validate, compile,
//                      run, write: what a user waits for
//
// Each is repeated (--repeat N, default 30) and the median reported; the last line is the ratio
// "tentacle run / bare step loop" the issue asks to bring within 2. Run from a Release build:
//   ./build/bench/process_benchmark [--repeat N] [--cli path/to/tentacle]
// Note the machine load (uptime) with the numbers: the timings are wall clock.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <iostream>
#include <string>
#include <vector>

#include "tentacle/io/run_writer.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/run.hpp"

extern char** environ;

using namespace tentacle;
namespace fs = std::filesystem;

namespace {

// wall and CPU time of one call, ms (CPU: this process, or the child's user + system time from wait4)
struct Sample {
  double wall = 0.0, cpu = 0.0;
};

double cpu_now_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double tv_ms(const timeval& tv) { return 1e3 * static_cast<double>(tv.tv_sec) + 1e-3 * static_cast<double>(tv.tv_usec); }

// median over `repeat` calls (after one warm-up) of wall and CPU time; f returns the child's CPU time, or < 0
// when the work ran in this process
Sample median(int repeat, const std::function<double()>& f) {
  std::vector<double> wall, cpu;
  f();  // warm up (page cache, first-touch allocations)
  for (int i = 0; i < repeat; ++i) {
    const auto a = std::chrono::steady_clock::now();
    const double c0 = cpu_now_ms();
    const double child = f();
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    cpu.push_back(child >= 0 ? child : cpu_now_ms() - c0);
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

Sample median(int repeat, const std::function<void()>& f) {
  return median(repeat, std::function<double()>([&] {
                  f();
                  return -1.0;
                }));
}

// runs the command, returns the child's CPU time (user + system), ms; sets rc
double spawn_and_wait(const std::vector<std::string>& args, int& rc) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) {
    rc = -1;
    return 0.0;
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return tv_ms(ru.ru_utime) + tv_ms(ru.ru_stime);
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 30;
#ifdef TENTACLE_CLI_PATH
  std::string cli = TENTACLE_CLI_PATH;
#else
  std::string cli = "build/tentacle";
#endif
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
    else if (std::strcmp(argv[i], "--cli") == 0 && i + 1 < argc) cli = argv[++i];
    else {
      std::cerr << "usage: process_benchmark [--repeat N] [--cli path/to/tentacle]\n";
      return 2;
    }
  }
  Diagnostics diags;
  const ScenarioSpec spec = parse_scenario(default_scenario_yaml(), {}, diags);
  if (!diags.ok()) {
    std::cerr << diags.to_string();
    return 2;
  }
  const fs::path tmp = fs::temp_directory_path() / ("tentacle-process-bench-" + std::to_string(getpid()));
  fs::create_directories(tmp);
  const Model model = compile(spec);

  const Sample bare = median(repeat, [&] {
    Data d = make_data(model);
    while (step(model, d) == RunStatus::kRunning) {
    }
  });
  const Sample looped = median(repeat, [&] {
    Data d = make_data(model);
    run(model, d, {});
  });
  fs::create_directories(tmp / "writer");
  const Sample written = median(repeat, [&] {
    Data d = make_data(model);
    RunDirectoryWriter w(spec, tmp / "writer");
    RunObserver* obs[] = {&w};
    run(model, d, obs);
  });
  const Sample compiled = median(repeat, [&] { (void)compile(spec); });
  std::ostringstream sink;
  RunOptions opts;
  opts.out_dir = (tmp / "in-process").string();
  opts.progress = false;
  opts.force = true;  // the same directory every repetition
  const Sample in_process = median(repeat, [&] { run_to_directory(spec, opts, sink); });
  int rc = 0;
  const std::string out = (tmp / "cli").string();
  const Sample process = median(repeat, std::function<double()>([&] {
                                  return spawn_and_wait({cli, "run", "--quiet", "--force", "--out", out}, rc);
                                }));
  std::error_code ec;
  fs::remove_all(tmp, ec);
  if (rc != 0) {
    std::cerr << "process_benchmark: " << cli << " run --quiet failed (exit code " << rc << ")\n";
    return 1;
  }
  double load[3] = {0, 0, 0};
  getloadavg(load, 3);
  std::printf("Sequence 1 (default scenario), %lld steps, median of %d runs, load average %.1f [ms]\n",
              static_cast<long long>(model.total_steps), repeat, load[0]);
  std::printf("                         wall      CPU\n");
  const auto line = [](const char* what, const Sample& x) { std::printf("  %-20s %8.2f %8.2f\n", what, x.wall, x.cpu); };
  line("bare step loop", bare);
  line("run() loop", looped);
  line("run() + writer", written);
  line("compile()", compiled);
  line("run_to_directory", in_process);
  line("tentacle run --quiet", process);
  std::printf("  (%s)\n", cli.c_str());
  std::printf("ratio tentacle run / bare step loop: wall %.2f, CPU %.2f (target <= 2)\n", process.wall / bare.wall,
              process.cpu / bare.cpu);
  return 0;
}
