#pragma once
/// \file sweep_plan.hpp
/// A checked sweep, expanded: its tasks, each task's overrides, and the columns of its results table.
///
/// Tasks. n_tasks = n_grid * n_samples, n_grid the number of grid points (the product of the axis lengths for
/// combine: cross, their common length for zip, 1 without axes) and n_samples = max(1, random.samples). Task i
/// is grid point g = i / n_samples with sample j = i % n_samples; for cross the last axis varies fastest.
/// Task i's overrides, applied over the base scenario in this order:
///   spec.sets, then `axis.path=value` per axis, then `draw.path=x` per draw (x = the draw's quantile of the
///   design's point j, format_number), then `seed_path=task_seed(seed, i)` (unless seed_path is "").
/// So a task is a function of (sweep file, base scenario, i): never of the worker, the shard or the order.
///
/// Columns of the results table (results.csv, docs/sweeps.md): `task`, one per axis (its path), one per draw
/// (its path), `seed` (unless seed_path is ""), then the metrics' columns:
///   status, message, t_end, t_fail, steps, warnings          one each
///   initial_error, final_error, settling_time, peak_torque,  one per phase of the base scenario:
///   unmodelled                                               "<metric>.<phase name>"
///   certificate                                              per controlled phase of the base and channel (theta;
///                                                            q in 3-D): "cert.<phase>.<channel>.printed",
///                                                            ".corrected", ".gamma", ".margin"
///   final.<column>                                           "final.<column>"
/// The base scenario is the base file with `set` applied; a task with fewer phases leaves the missing cells empty.
///
/// make_plan checks, all at once (field names as in the sweep file, exit 2 in the CLI):
///   - the base scenario with `set` applied reads and validates (its problems, prefixed "base: ");
///   - every axis value reads at its path ("axes[0].values[3] = abc: controller.k1: must be a number"), every
///     draw's path takes a number (its median quantile), seed_path takes an unsigned integer: an unknown path
///     is named with the reader's suggestion ("axes[0].path = controller.k11: unknown key (did you mean 'k1'?)");
///   - every final.<column> is a column of the base scenario's run (timeseries.csv names).
/// A task whose own scenario fails validation (a draw out of range, say) is not bad input: it is run as a result
/// with status "invalid" and the problems as its message (task_runner.hpp).
///
/// Fingerprint: FNV-1a 64 of the sweep file's bytes, then the base scenario's text, then every override text
/// of task 0; as 16 lower-case hex digits. A results directory made by one fingerprint refuses another.

#include <cstdint>
#include <string>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sweep/sweep_spec.hpp"

namespace tentacle::sweep {

/// What a metric column reads (task_runner.hpp fills it).
struct Column {
  enum class Kind {
    kTask, kAxis, kDraw, kSeed,
    kStatus, kMessage, kTEnd, kTFail, kSteps, kWarnings,
    kInitialError, kFinalError, kSettlingTime, kPeakTorque, kUnmodelled,  // per phase
    kCertPrinted, kCertCorrected, kCertGamma, kCertMargin,                // per phase and channel
    kFinal,
  };
  std::string name;   ///< the header text
  Kind kind = Kind::kTask;
  int index = 0;      ///< axis or draw index; the phase index for per-phase metrics and certificates
  int channel = 0;    ///< certificates: 0 theta, 1 q
  std::string final_column;  ///< kFinal: the Monitor column name
};

struct SweepPlan {
  SweepSpec spec;
  std::string sweep_text;        ///< the sweep file's bytes
  std::string base_text;         ///< the base scenario's YAML (the file, or the embedded default)
  ScenarioSpec base_spec;        ///< the base scenario with `set` applied, validated: its phases name the columns
  std::size_t n_grid = 1, n_samples = 1, n_tasks = 1;
  std::vector<std::vector<double>> draw_values;  ///< n_samples x draws: the drawn parameter values
  std::vector<Column> columns;
  std::string fingerprint;       ///< 16 hex digits

  /// Task i's overrides (see the file comment). Throws std::out_of_range for i >= n_tasks.
  [[nodiscard]] std::vector<std::string> overrides(std::size_t i) const;
  /// Task i's cells of the kAxis, kDraw and kSeed columns, in column order (the values as --set took them).
  [[nodiscard]] std::vector<std::string> parameter_cells(std::size_t i) const;
  /// The grid point of task i: one value index per axis.
  [[nodiscard]] std::vector<std::size_t> grid_index(std::size_t i) const;
  /// The header line's cells (the columns' names).
  [[nodiscard]] std::vector<std::string> header() const;
};

/// Checks and expands `spec` (see the file comment); `sweep_text` is the sweep file's bytes (fingerprint).
/// Problems go to `diags`; the plan is meaningful only when diags.ok().
SweepPlan make_plan(const SweepSpec& spec, const std::string& sweep_text, Diagnostics& diags);

/// load_sweep_file + make_plan; throws InputError with every problem.
SweepPlan load_plan(const std::string& sweep_path);
/// The same from text (`file_dir` resolves base, `stem` names an unnamed sweep); throws InputError.
SweepPlan plan_from_text(const std::string& text, const std::string& file_dir, const std::string& stem);

}  // namespace tentacle::sweep
