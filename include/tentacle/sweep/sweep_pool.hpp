#pragma once
/// \file sweep_pool.hpp
/// `tentacle sweep`: runs one shard of a plan on a local pool of worker processes, into a sweep directory
/// (results_table.hpp), resumable.
///
/// The pool. `jobs` worker processes are forked from the (single-threaded) caller; each runs task after task
/// (task_runner.hpp) as the parent hands them out over a pipe, and sends each result back as its CSV line.
/// The parent alone writes the journal, so lines never interleave. A worker that dies (a signal, an abort) has
/// its task recorded as "crashed" with the signal's name, and a new worker takes its place: the sweep goes on.
/// Results are recorded in the order they finish; the merge orders them, so the table never depends on jobs.
///
/// Resume. Tasks already in the shard's journal are skipped (a crashed one is run again); the directory's
/// manifest refuses a changed sweep file or base scenario. On a stop request (SIGINT/SIGTERM) the parent stops
/// handing out tasks, lets the running ones finish (a second signal kills them: their tasks stay undone), and
/// returns with interrupted set; a rerun goes on from there.
///
/// At the end, when every task of every shard has a line, results.csv is written (merge_results): by the shard
/// that finishes last, or by `tentacle sweep merge DIR`.
///
/// Progress (stderr, about twice a second when `progress`): tasks done / total, failed (status not finished),
/// tasks per second, time left.
///
/// Test hook: the environment variable TENTACLE_SWEEP_CRASH_TASKS="3,17" makes a worker abort() when it starts
/// one of these tasks (to test the crash path; docs/sweeps.md).

#include <atomic>
#include <cstddef>
#include <ostream>
#include <string>

#include "tentacle/sweep/results_table.hpp"
#include "tentacle/sweep/sweep_plan.hpp"

namespace tentacle::sweep {

struct SweepOptions {
  std::string out_dir = "sweep-out";
  int jobs = 1;                       ///< worker processes, >= 1
  Shard shard;                        ///< {0, 1}: the whole sweep
  bool keep_runs = false;             ///< DIR/runs/task-<i>/ per task
  bool progress = true;
  const std::atomic<bool>* stop = nullptr;
};

struct SweepOutcome {
  std::size_t shard_tasks = 0;        ///< tasks of this shard
  std::size_t skipped = 0;            ///< already in the journal
  std::size_t ran = 0;                ///< run now (crashed included)
  std::size_t not_finished = 0;       ///< of those run now: status other than finished (a result, not an error)
  std::size_t crashed = 0;
  bool interrupted = false;
  bool merged = false;                ///< results.csv written
  double wall_seconds = 0.0;
};

/// Runs shard `options.shard` of `plan` into options.out_dir (see the file comment). Throws InputError (another
/// sweep's directory, jobs < 1) and OutputError (cannot write) before any task runs.
SweepOutcome run_sweep(const SweepPlan& plan, const SweepOptions& options, std::ostream& log);

}  // namespace tentacle::sweep
