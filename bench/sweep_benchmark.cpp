// The sweep runner's cost on this machine (issue 12): tasks per second per core on the Sequence 1 gain map (k1 x k2,
// 40 x 25 = 1000 tasks of the embedded default, 4 s each), the overhead per task beyond the run itself, and the
// speedup from 1 to 2 worker processes. A plain program: it measures whole sweeps over wall time.
//
//   bare run()      parse + validate + compile + make_data + sim::run() of a task's scenario, no observer
//   run_task()      the same task through sweep::run_task (its observer, the certificate-free metrics, the cells)
//   sweep, N jobs   sweep::run_sweep over the whole map into a temporary directory: fork, pipes, journal, merge
//
// overhead per task: of the pool = sweep wall per task (1 job) - the tasks' own wall inside it (its timing file);
// of run_task = run_task - bare run, both timed one by one on the same tasks.
// Run from a Release build:  ./build/bench/sweep_benchmark [--tasks N] [--duration S] [--sample K]
//   --tasks N     a smaller map (k2 keeps 25 values, k1 ceil(N / 25)): default 1000
//   --duration S  phases[0].duration of every task, s (default 4, the paper's Sequence 1)
//   --sample K    tasks timed one by one for the bare run() and run_task() rows (default 50, spread over the map)
//   --metrics M   the metric list (default "status, t_fail, final_error, settling_time, peak_torque"; the shipped map
//                 scenarios/sweeps/seq1_gain_map.yaml adds "initial_error, certificate, unmodelled")
// Note the machine load (uptime) with the numbers: they are wall clock.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sim/run.hpp"
#include "tentacle/sweep/sweep_plan.hpp"
#include "tentacle/sweep/sweep_pool.hpp"
#include "tentacle/sweep/task_runner.hpp"

using namespace tentacle;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string gain_map(std::size_t n_k1, std::size_t n_k2, double duration, const std::string& metrics) {
  return fmt::format(R"(name: seq1_gain_map_bench
set:
  phases[0].duration: {}
  output.snapshots: []
axes:
  - {{path: controller.k1, linspace: [1, 60, {}]}}
  - {{path: controller.k2, linspace: [1, 30, {}]}}
metrics: [{}]
)",
                     duration, n_k1, n_k2, metrics);
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t tasks = 1000, sample = 50;
  double duration = 4.0;
  std::string metrics = "status, t_fail, final_error, settling_time, peak_torque";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--tasks" && i + 1 < argc) tasks = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--duration" && i + 1 < argc) duration = std::strtod(argv[++i], nullptr);
    else if (a == "--sample" && i + 1 < argc) sample = std::strtoul(argv[++i], nullptr, 10);
    else if (a == "--metrics" && i + 1 < argc) metrics = argv[++i];
    else {
      std::cerr << "usage: sweep_benchmark [--tasks N] [--duration S] [--sample K] [--metrics 'status, certificate']\n";
      return 2;
    }
  }
  const std::size_t n_k2 = 25, n_k1 = std::max<std::size_t>(1, (tasks + n_k2 - 1) / n_k2);
  const sweep::SweepPlan plan = sweep::plan_from_text(gain_map(n_k1, n_k2, duration, metrics), "", "bench");
  sample = std::clamp<std::size_t>(sample, 1, plan.n_tasks);
  std::vector<std::size_t> picks;
  for (std::size_t k = 0; k < sample; ++k) picks.push_back(k * plan.n_tasks / sample);

  // bare run() and run_task() of the same tasks, one by one
  double bare = 0.0, bare_loop = 0.0, task = 0.0;
  for (const std::size_t i : picks) {
    const auto t0 = Clock::now();
    Diagnostics d;
    const ScenarioSpec spec = parse_scenario(plan.base_text, plan.overrides(i), d);
    d.append(validate(spec));
    const Model model = compile(spec);
    Data data = make_data(model);
    const RunSummary s = run(model, data, {});
    bare += seconds_since(t0);
    bare_loop += s.wall_seconds;
    task += sweep::run_task(plan, i).wall_seconds;
  }
  bare /= static_cast<double>(picks.size());
  bare_loop /= static_cast<double>(picks.size());
  task /= static_cast<double>(picks.size());

  // whole sweeps
  std::string tmpl = (fs::temp_directory_path() / "tentacle-sweep-bench-XXXXXX").string();
  if (::mkdtemp(tmpl.data()) == nullptr) {
    std::cerr << "cannot create a temporary directory\n";
    return 1;
  }
  const fs::path tmp = tmpl;
  std::ostringstream quiet;
  double wall[3] = {0, 0, 0}, in_sweep_task = 0.0;
  std::size_t not_finished = 0;
  for (const int jobs : {1, 2}) {
    sweep::SweepOptions o;
    o.out_dir = (tmp / ("jobs" + std::to_string(jobs))).string();
    o.jobs = jobs;
    o.progress = false;
    const sweep::SweepOutcome r = sweep::run_sweep(plan, o, quiet);
    wall[jobs] = r.wall_seconds;
    not_finished = r.not_finished;
    if (jobs == 1) {
      // the tasks' own wall times inside this sweep (its timing file): what the pool adds is the rest
      std::ifstream timing(fs::path(o.out_dir) / "shards" / "timing-0-of-1.csv");
      std::string line;
      std::getline(timing, line);
      std::size_t count = 0;
      while (std::getline(timing, line)) {
        in_sweep_task += std::strtod(line.c_str() + line.find(',') + 1, nullptr);
        ++count;
      }
      if (count > 0) in_sweep_task /= static_cast<double>(count);
    }
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);

  const double n = static_cast<double>(plan.n_tasks);
  std::cout << fmt::format("sweep benchmark: {} tasks ({} x {} gain map of Sequence 1, {} s each; {} not finished), "
                           "{} tasks timed one by one; metrics [{}]\n",
                           plan.n_tasks, n_k1, n_k2, duration, not_finished, picks.size(), metrics);
  std::cout << fmt::format("{:<40} {:>12}\n", "", "ms per task");
  std::cout << fmt::format("{:<40} {:>12.3f}\n", "bare run() loop (sim::run wall only)", 1e3 * bare_loop);
  std::cout << fmt::format("{:<40} {:>12.3f}\n", "bare parse+validate+compile+run()", 1e3 * bare);
  std::cout << fmt::format("{:<40} {:>12.3f}\n", "run_task()", 1e3 * task);
  std::cout << fmt::format("{:<40} {:>12.3f}\n", "run_task() inside the 1-job sweep", 1e3 * in_sweep_task);
  std::cout << fmt::format("{:<40} {:>12.3f}\n", "sweep, 1 job (wall / tasks)", 1e3 * wall[1] / n);
  std::cout << fmt::format("{:<40} {:>12.3f}\n", "sweep, 2 jobs (wall / tasks)", 1e3 * wall[2] / n);
  std::cout << fmt::format("overhead per task: of the pool (sweep wall / tasks - run_task inside it) = {:.3f} ms; "
                           "of run_task over a bare run (one by one) = {:.3f} ms\n",
                           1e3 * (wall[1] / n - in_sweep_task), 1e3 * (task - bare));
  std::cout << fmt::format("tasks/s per core: {:.1f} (1 job), {:.1f} (2 jobs); speedup 1 -> 2 jobs: {:.2f}x\n",
                           n / wall[1], n / wall[2] / 2.0, wall[1] / wall[2]);
  return 0;
}
