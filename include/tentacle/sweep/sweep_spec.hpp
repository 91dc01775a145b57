#pragma once
/// \file sweep_spec.hpp
/// A sweep file (YAML): a base scenario, fixed overrides, axes, random draws and the metrics to keep
/// (docs/sweeps.md is the user's reference). Every key but `axes` or `random` is optional; at least one of
/// them must give a task.
///
///   name: seq1_gain_map                 # default: the file's stem
///   base: ../paper/seq1.yaml            # relative to the sweep file's folder; omitted: the embedded default
///   set:                                # fixed overrides of every task, the paths and values of --set
///     output.snapshots: []
///     phases[0].duration: 2.0
///   axes:                               # each: path + one of values / linspace / logspace / range
///     - {path: controller.k1, linspace: [0, 60, 31]}    # start, stop, count (both ends included)
///     - {path: controller.k2, logspace: [0, 2, 21]}     # 10^start .. 10^stop, count
///     - {path: controller.timing, values: [continuous, sampled]}   # any YAML value (a list, a map, an enum)
///     - {path: plant.nodes, range: [24, 96, 24]}        # start, stop (inclusive), step: 24, 48, 72, 96
///   combine: cross                      # cross (every combination, the last axis fastest) or zip (the i-th
///                                       # value of every axis; all axes of one length)
///   random:
///     samples: 200                      # draws per grid point (the same draws at every grid point)
///     design: latin_hypercube           # random | latin_hypercube | sobol (sweep/sampling.hpp)
///     draws:
///       - {path: plant.theta.EI, dist: normal, mean: 0.1, std: 0.01}
///       - {path: plant.theta.b, dist: lognormal, median: 0.06, sigma: 0.2}
///       - {path: sensors.angle_network.sampling.noise_std, dist: uniform, low: 0, high: 0.002}
///   seed: 7                             # master seed (default 1): the designs and every task's seed
///   seed_path: seed                     # the scenario field given each task's seed (sampling.hpp task_seed);
///                                       # "" keeps the scenario's own seed in every task
///   metrics: [status, final_error, settling_time, peak_torque, certificate, final.tip_x]
///
/// Metrics (docs/sweeps.md; columns in sweep_plan.hpp):
///   status         the run's status (finished, diverged, ... sim/simulation.hpp) or invalid / error / crashed
///   message        why it ended (text)
///   t_end, t_fail, steps
///   initial_error, final_error, settling_time, peak_torque    per phase (sim/run.hpp PhaseMetrics)
///   unmodelled     per phase: the empirical bound of the unmodelled term along the trajectory (task_runner.hpp)
///   certificate    per controlled phase and channel: printed and corrected verdicts (1/0), gamma* and the
///                  corrected certificate's margin at its alpha* (control/check_gains.hpp)
///   warnings       how many kinds of runtime warning occurred (sim/warnings.hpp)
///   final.<column> a column of the run's final row (timeseries.csv names: final.tip_x, final.V, ...)
/// Default: [status, t_fail, final_error, settling_time, peak_torque].
///
/// Diagnostics (all at once, `field = value: rule`, exit 2 in the CLI): unknown keys, wrong types, an axis
/// without values or with a count < 1, a logspace/linspace of the wrong length, range with step 0 or the wrong
/// sign, zip axes of different lengths, a distribution with a negative or zero spread, samples < 0, draws
/// without samples (and samples without draws), an unknown metric, a duplicate path among axes and draws.
/// Scenario paths and values are checked against the scenario by make_plan (sweep_plan.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/sweep/sampling.hpp"

namespace tentacle::sweep {

struct AxisSpec {
  std::string path;                 ///< a scenario path, as --set takes it ("controller.k1", "phases[1].duration")
  std::vector<std::string> values;  ///< each a YAML text (as --set's value), in the axis's order
  std::string source;               ///< "values", "linspace", "logspace" or "range" (as written)
};

struct DrawSpec {
  std::string path;
  Distribution dist;
};

struct RandomSpec {
  std::size_t samples = 0;          ///< 0: no random part
  Design design = Design::kRandom;
  std::vector<DrawSpec> draws;
};

enum class Combine { kCross, kZip };

struct SweepSpec {
  std::string name;
  std::string base;                  ///< as written ("" = the embedded default)
  std::string base_path;             ///< base resolved against the sweep file's folder ("" = default)
  std::vector<std::string> sets;     ///< "path=value", in file order
  std::vector<AxisSpec> axes;
  Combine combine = Combine::kCross;
  RandomSpec random;
  std::uint64_t seed = 1;
  std::string seed_path = "seed";
  std::vector<std::string> metrics;  ///< as written, or the default list
};

/// The default metric list.
const std::vector<std::string>& default_metrics();

/// Reads sweep-file text; `file_dir` resolves `base` (empty: the current directory); `stem` names an
/// unnamed sweep. Problems go to `diags` (field paths as in the file: "axes[1].linspace", "random.draws[0].std").
SweepSpec parse_sweep(const std::string& text, const std::string& file_dir, const std::string& stem,
                      Diagnostics& diags);

/// Reads the file at `path` (an unreadable file: `<path>: cannot read the sweep file`) and parses it.
/// *text receives the file's bytes when non-null (the plan's fingerprint covers them).
SweepSpec load_sweep_file(const std::string& path, Diagnostics& diags, std::string* text = nullptr);

}  // namespace tentacle::sweep
