#pragma once
/// \file task_runner.hpp
/// One task of a sweep: its scenario (base + the task's overrides, sweep_plan.hpp), validated, compiled, run to
/// its end without a timeseries (the run loop of sim/run.hpp with one observer of its own), and its cells of the
/// results table. Optionally also its run directory (--keep-runs: run_to_directory, the files of `tentacle run`).
///
/// A task's outcome is data, never an exception:
///   - status = the run's status (finished, diverged, design_failed, ...: sim/simulation.hpp to_string);
///     a diverged run is a result like any other;
///   - status "invalid": the task's scenario fails validation; message = its problems joined by "; ";
///   - status "error": an exception while running it (its what() as the message);
///   - status "crashed": the worker process died on it (crashed_row; the pool records it, sweep_pool.hpp).
/// Cells of metrics a task cannot give (a phase never reached, no certificate of an uncontrolled phase, a
/// failed task's final row) are empty.
///
/// Numbers are format_number (shortest round trip), so a cell reads back to the same double; integers (task,
/// seed, steps, verdicts, warnings) as plain integers. Nothing depends on the wall clock: the same task gives the
/// same cells, bytes and all.
///
/// `unmodelled.<phase>` (the empirical size of Assumption 1's term, spec §7.5). Along the phase's controller
/// error e(t) (sim/run.hpp controller_error, every step), with e' and e'' by central differences, the reduced
/// closed loop of the phase's theorem (control/check_gains.hpp ReducedPoles: mass, damping, stiffness of the
/// theta channel) leaves the residual  dh = mass e'' + damping e' + stiffness e: what the reduced model does not
/// explain. The cell is max |dh| / (|e| + |e'|) over the phase's interior steps where |e| + |e'| is at least
/// 1 % of its largest value in the phase (the converged tail, where both vanish, is left out): the smallest M
/// for which |dh| <= M (|e| + |e'|) held along this trajectory. Empty for an uncontrolled phase or fewer than
/// 5 steps. Sensor noise enters e'' and inflates it: read it on noiseless runs.

#include <string>
#include <vector>

#include "tentacle/sweep/sweep_plan.hpp"

namespace tentacle::sweep {

struct TaskOptions {
  /// Non-empty: also write the task's run directory here (replaced if present).
  std::string run_dir;
};

struct TaskResult {
  std::size_t index = 0;
  std::string status;               ///< as in the status cell
  std::vector<std::string> cells;   ///< one per plan column, in column order
  double wall_seconds = 0.0;        ///< of the task (not in the table: it is not deterministic)
  [[nodiscard]] bool finished() const { return status == "finished"; }
};

/// Runs task `index` of `plan` (see the file comment). Throws std::out_of_range for index >= plan.n_tasks only.
TaskResult run_task(const SweepPlan& plan, std::size_t index, const TaskOptions& options = {});

/// The row of a task whose worker died: status "crashed", `why` as its message ("signal 11 (Segmentation
/// fault)"), the parameter cells filled, the rest empty.
TaskResult crashed_result(const SweepPlan& plan, std::size_t index, const std::string& why);

}  // namespace tentacle::sweep
