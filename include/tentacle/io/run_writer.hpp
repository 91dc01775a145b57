#pragma once
/// \file run_writer.hpp
/// Runs a scenario and writes its output directory (the contract users and later tools rely on):
///
///   DIR/resolved.yaml    the fully resolved scenario (every default filled in), written before the run;
///   DIR/timeseries.csv   header row, then one row every output.sample_every seconds (columns: sim/monitor.hpp);
///                        a cell that does not apply in a phase is empty; not written when
///                        output.timeseries is false (sweeps);
///   DIR/shapes.csv       t, s, theta, q, x, y, z, kappa_theta, kappa_q: a row per node per snapshot;
///   DIR/summary.json     status, message, t_end, steps, wall_seconds, final tip position and curvatures,
///                        per-phase controller design (tau_d, desired weighted state, ...), diagnostics,
///                        `performance`: per phase the final error, the 2 % settling time and the peak |tau|,
///                        computed at step resolution by the run loop (sim/run.hpp), and `warnings`: one
///                        object per runtime warning kind that occurred (sim/warnings.hpp) with its kind,
///                        count, first_time [s], worst value and message.
///
/// Rows are written as the run goes, so a run that fails numerically leaves valid files holding everything
/// up to the last good state; the summary then says why and when. Numbers are written in shortest
/// round-trip form: the same scenario and seed give byte-identical files, except summary.json's
/// `wall_seconds`.
///
/// The writer is one observer of the run loop (RunDirectoryWriter below); run_to_directory is compile() +
/// make_data() + sim::run() with it.

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sim/observer.hpp"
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
  int exit_code = 0;      ///< 0 finished, 1 numerical failure (or interrupted)
  std::vector<std::string> warnings;  ///< runtime warnings that occurred (summary.json "warnings" messages)
};

/// DIR (or a file in it) cannot be created or written: a usage problem (exit code 2), not a numerical one.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The observer that writes DIR's timeseries.csv, shapes.csv and summary.json (resolved.yaml is written by
/// write_resolved). Opens its files in on_start, writes rows in on_step, the summary in on_finish. Throws
/// OutputError when a file cannot be written. `started` is the wall time summary.json's wall_seconds counts from.
class RunDirectoryWriter final : public RunObserver {
 public:
  RunDirectoryWriter(const ScenarioSpec& spec, std::filesystem::path dir,
                     std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now());
  ~RunDirectoryWriter() override;
  RunDirectoryWriter(const RunDirectoryWriter&) = delete;
  RunDirectoryWriter& operator=(const RunDirectoryWriter&) = delete;
  void on_start(const Model& m, const Data& d) override;
  void on_step(const Model& m, const Data& d) override;
  void on_finish(const Model& m, const Data& d, const RunSummary& summary) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Creates DIR and writes DIR/resolved.yaml. Throws OutputError.
void write_resolved(const ScenarioSpec& spec, const std::filesystem::path& dir);

/// Compiles, runs and writes DIR. Throws InputError for invalid input (exit code 2 is the caller's) and
/// OutputError when DIR cannot be written. `stop` (may be null): a stop request, see sim/run.hpp.
RunOutcome run_to_directory(const ScenarioSpec& spec, const RunOptions& opts, std::ostream& log,
                            const std::atomic<bool>* stop = nullptr);

}  // namespace tentacle
