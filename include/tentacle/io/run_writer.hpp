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
/// make_data() + sim::run() with it (and RunOptions::observers after it). What it records is
/// sim/record_schedule.hpp's schedule and summary.json is io/run_summary.hpp's text: another recorder using both
/// records the same rows and the same summary. A controller that fails (status controller_failed,
/// sim/simulation.hpp) ends the run like a numerical failure: files valid up to the last good state.
///
/// Output safety (io/output_directory.hpp, docs/outputs_safety.md): run_to_directory writes the files into a
/// staging directory beside DIR and publishes it as DIR by a rename after summary.json, so DIR never holds a
/// half-written run; a lock beside DIR refuses a second run on it; an earlier run in DIR is refused unless
/// `force`; every write is checked (a failure throws OutputError, nothing is published, DIR stays as it was).
/// When `stop` becomes true the run ends at the next step boundary with status `interrupted`, its rows whole,
/// t_end the time reached, and is published like any other.

#include <atomic>
#include <chrono>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "tentacle/io/output_error.hpp"
#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sim/observer.hpp"
#include "tentacle/sim/run.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {

struct RunOptions {
  std::string out_dir = "tentacle-out";
  bool progress = true;   ///< a progress line on stderr for runs longer than about two seconds
  bool force = false;     ///< replace an earlier run in out_dir (else refused: OutputError)
  const std::atomic<bool>* stop = nullptr;  ///< checked before every step: true ends the run as interrupted
  /// The caller's controllers per phase, passed to make_data (sim/simulation.hpp ExternalControllers): empty =
  /// none (a phase with controller.kind = external then throws InputError), else one entry per phase.
  ExternalControllers external;
  /// More observers of the run (not owned), called after the directory writer, in this order, with the same
  /// calls (on_start, on_step, on_finish) it gets. An exception from one ends the run: nothing is published.
  std::vector<RunObserver*> observers;
  /// The model compiled from `spec` when the caller has it already (the Python binding compiles first to make its
  /// controllers); null: run_to_directory compiles. Must be compile(spec)'s result for the same spec.
  std::shared_ptr<const Model> model;
  /// When set, every command of the run comes from this source (sim/command_source.hpp; the simulated rig of
  /// `tentacle rig serve`), attached after make_data with its instants every command_period_steps steps.
  CommandSource* command_source = nullptr;
  int command_period_steps = 1;
  /// When set, changes the physics between steps (sim/perturbation.hpp: the viewer's live commands, or their
  /// replay by `tentacle run --commands`), as RunControl::perturbation.
  PerturbationSource* perturbation = nullptr;
};

struct RunOutcome {
  RunStatus status = RunStatus::kRunning;
  std::string message;
  double t_end = 0.0;
  long long steps = 0;
  double wall_seconds = 0.0;
  int exit_code = 0;      ///< 0 finished, 1 numerical or controller failure (or interrupted)
  std::vector<std::string> warnings;  ///< runtime warnings that occurred (summary.json "warnings" messages)
  RunSummary summary;       ///< the run loop's full summary (sim/run.hpp): per-phase metrics, warnings
  std::string summary_json; ///< the text of DIR/summary.json
};

/// The observer that writes DIR's timeseries.csv, shapes.csv and summary.json (resolved.yaml is written by
/// write_resolved). Opens its files in on_start, writes rows in on_step, the summary in on_finish. Throws
/// OutputError when a file cannot be written. `started` is the wall time summary.json's wall_seconds counts from.
class RunDirectoryWriter final : public RunObserver {
 public:
  /// Writes into `dir`; messages name the files `display`/NAME (default: dir itself; run_to_directory writes
  /// into its staging directory and names the files by the published DIR).
  RunDirectoryWriter(const ScenarioSpec& spec, std::filesystem::path dir,
                     std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now(),
                     std::string display = {});
  ~RunDirectoryWriter() override;
  RunDirectoryWriter(const RunDirectoryWriter&) = delete;
  RunDirectoryWriter& operator=(const RunDirectoryWriter&) = delete;
  void on_start(const Model& m, const Data& d) override;
  void on_step(const Model& m, const Data& d) override;
  void on_finish(const Model& m, const Data& d, const RunSummary& summary) override;
  /// The text written as summary.json (io/run_summary.hpp run_summary_json); empty before on_finish.
  [[nodiscard]] const std::string& summary_json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Creates DIR and writes DIR/resolved.yaml. Throws OutputError.
void write_resolved(const ScenarioSpec& spec, const std::filesystem::path& dir);

/// Compiles, runs and writes DIR. Throws InputError for invalid input (exit code 2 is the caller's) and
/// OutputError (io/output_error.hpp) when DIR is refused or cannot be written; then nothing is published.
RunOutcome run_to_directory(const ScenarioSpec& spec, const RunOptions& opts, std::ostream& log);

}  // namespace tentacle
