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

#include <iosfwd>
#include <stdexcept>
#include <string>

#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {

struct RunOptions {
  std::string out_dir = "tentacle-out";
  bool progress = true;   ///< a progress line on stderr for runs longer than about two seconds
};

struct RunOutcome {
  RunStatus status = RunStatus::kRunning;
  std::string message;
  double t_end = 0.0;
  long long steps = 0;
  double wall_seconds = 0.0;
  int exit_code = 0;      ///< 0 finished, 1 numerical failure
};

/// DIR (or a file in it) cannot be created or written: a usage problem (exit code 2), not a numerical one.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Compiles, runs and writes DIR. Throws InputError for invalid input (exit code 2 is the caller's) and
/// OutputError when DIR cannot be written.
RunOutcome run_to_directory(const ScenarioSpec& spec, const RunOptions& opts, std::ostream& log);

}  // namespace tentacle
