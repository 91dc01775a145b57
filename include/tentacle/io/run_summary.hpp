#pragma once
/// \file run_summary.hpp
/// The text of a run directory's summary.json (io/run_writer.hpp, docs/outputs.md): one function, used by the
/// run-directory writer and by any other recorder of a run (the Python binding's), so both give the same bytes.

#include <string>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sim/run.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {

/// summary.json of a run of `spec` (compiled to `m`) that ended in `d` with the run loop's summary `s`
/// (sim/run.hpp), as JSON indented by 2 with a final newline. `names` are the Monitor's column names
/// (sim/monitor.hpp), `row`/`present` the final Monitor row: Monitor::evaluate of `d` when d.status is
/// kFinished, kInterrupted or kControllerFailed (the data then hold a valid state), else the last recorded row
/// (after a numerical failure the data do not hold a result). `wall_seconds` is written as summary.json's
/// wall_seconds. Throws std::invalid_argument when names, row and present differ in size or have fewer than the
/// 9 leading columns (t, tau, tip, kappa_tip) the summary reads.
std::string run_summary_json(const ScenarioSpec& spec, const Model& m, const Data& d, const RunSummary& s,
                             const std::vector<std::string>& names, const std::vector<double>& row,
                             const std::vector<char>& present, double wall_seconds);

/// Whether the final row of the summary is the data's own state (Monitor::evaluate of d): finished,
/// interrupted or a controller that failed; false after a numerical failure (the last recorded row then).
[[nodiscard]] bool summary_reads_final_state(RunStatus status);

}  // namespace tentacle
