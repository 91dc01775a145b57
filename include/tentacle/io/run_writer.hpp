#pragma once
/// \file run_writer.hpp
/// Runs a scenario and writes its output directory (the contract users and later tools rely on):
///
///   DIR/resolved.yaml    the fully resolved scenario (every default filled in), written before the run;
///   DIR/timeseries.csv   header row, then one row every output.sample_every seconds (columns: sim/monitor.hpp);
///                        a cell that does not apply in a phase is empty;
///   DIR/shapes.csv       t, s, theta, q, x, y, z, kappa_theta, kappa_q: a row per node per snapshot;
///   DIR/summary.json     status, message, t_end, steps, wall_seconds, final tip position and curvatures,
///                        per-phase controller design (tau_d, desired weighted state, ...), diagnostics, and
///                        `performance`: per phase the final error, the 2 % settling time and the peak |tau|.
///
/// Rows are written as the run goes, so a run that fails numerically leaves valid files holding everything
/// up to the last good state; the summary then says why and when. Numbers are written in shortest
/// round-trip form: the same scenario and seed give byte-identical files, except summary.json's
/// `wall_seconds`.
///
/// Output safety (io/output_directory.hpp, docs/outputs_safety.md): the files are written into a staging
/// directory beside DIR and published as DIR by a rename after summary.json, so DIR never holds a
/// half-written run; a lock beside DIR refuses a second run on it; an earlier run in DIR is refused unless
/// `force`; every write is checked (a failure throws OutputError, nothing is published, DIR stays as it was).
/// When `stop` becomes true the run ends at the next step boundary with status `interrupted`, its rows whole,
/// t_end the time reached, and is published like any other.

#include <atomic>
#include <iosfwd>
#include <string>

#include "tentacle/io/output_error.hpp"
#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {

struct RunOptions {
  std::string out_dir = "tentacle-out";
  bool progress = true;   ///< a progress line on stderr for runs longer than about two seconds
  bool force = false;     ///< replace an earlier run in out_dir (else refused: OutputError)
  const std::atomic<bool>* stop = nullptr;  ///< checked before every step: true ends the run as interrupted
};

struct RunOutcome {
  RunStatus status = RunStatus::kRunning;
  std::string message;
  double t_end = 0.0;
  long long steps = 0;
  double wall_seconds = 0.0;
  int exit_code = 0;      ///< 0 finished, 1 numerical failure or interrupted (the CLI maps interrupted to 128 + signal)
};

/// Compiles, runs and writes DIR. Throws InputError for invalid input (exit code 2 is the caller's) and
/// OutputError (io/output_error.hpp) when DIR is refused or cannot be written; then nothing is published.
RunOutcome run_to_directory(const ScenarioSpec& spec, const RunOptions& opts, std::ostream& log);

}  // namespace tentacle
