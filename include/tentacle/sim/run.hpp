#pragma once
/// \file run.hpp
/// The run loop: steps a Data to the end of its scenario, calls the observers (sim/observer.hpp), counts the
/// runtime warnings (sim/warnings.hpp) and measures each phase's performance. The CLI's `tentacle run` is this
/// loop with the run-directory writer as its observer (io/run_writer.hpp); there is no other copy of it.
///
///   const Model model = compile(spec);
///   Data data = make_data(model);
///   MyObserver obs;                           // a RunObserver
///   RunObserver* observers[] = {&obs};
///   const RunSummary s = run(model, data, observers);
///
/// The loop, per step: step(model, data) (sim/simulation.hpp); if the state is valid, check_warnings, the
/// per-phase metrics, then every observer's on_step, then (still running) RunControl::perturbation's apply; then the
/// stop request and the progress callback. It
/// allocates nothing itself inside the loop (the metrics' storage is reserved before the first step).
/// Every failure (numerical, a design, a controller that failed: RunStatus::kControllerFailed) ends the loop the
/// same way: no on_step for the failed step, then on_finish. A Data that make_data returned already stopped (the
/// first phase's design or first command failed) gets on_start and on_finish only.
///
/// Per-phase metrics (RunSummary::phases), at step resolution (every state the loop sees, t = 0 included, not
/// only recorded rows): `error` is the controller's error of the theta channel, omega~^d - omega~ (wsv_err_theta,
/// Theorem 1) or kappa_d(l) - kappa_m (kappa_err_theta, Theorem 2), as in sim/monitor.hpp; `final_error` its
/// last value in the phase, `settling_time_2pct` the last time (from the phase start) its distance from the final
/// value exceeds 2 % of its total change |e0 - e_final|; `peak_abs_tau_theta` the largest |tau_theta| applied
/// (applied_torque(), N m) in the phase. A phase without a working design has no error (has_error false).
/// A state belongs to the phase of d.phase when the loop sees it (the state at a phase's end time belongs to it).

#include <atomic>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "tentacle/sim/observer.hpp"
#include "tentacle/sim/perturbation.hpp"
#include "tentacle/sim/simulation.hpp"
#include "tentacle/sim/warnings.hpp"

namespace tentacle {

/// Per-phase performance (see above).
struct PhaseMetrics {
  std::string phase;              ///< phase name
  bool has_error = false;         ///< a working controller design, so an error signal
  std::string error;              ///< "wsv_err_theta" or "kappa_err_theta"
  double initial_error = 0.0;     ///< rad (Theorem 1) or rad/m (Theorem 2)
  double final_error = 0.0;
  double settling_time_2pct = 0.0;  ///< s from the phase start
  double peak_abs_tau_theta = 0.0;  ///< N m
};

struct RunSummary {
  RunStatus status = RunStatus::kRunning;
  std::string message;            ///< "ran to the end", why it failed, or "interrupted at t = ..."
  double t_end = 0.0;             ///< s, time of the last state
  long long steps = 0;
  double t_fail = 0.0;            ///< s, when status is a failure
  double wall_seconds = 0.0;      ///< of the loop (not of compile())
  std::vector<PhaseMetrics> phases;  ///< one per phase of the model (phases never begun keep their defaults)
  Warnings warnings;              ///< = Data::warnings at the end
  [[nodiscard]] bool finished() const { return status == RunStatus::kFinished; }
};

/// Options of the loop (not io's RunOptions, which names the output directory).
struct RunControl {
  /// When non-null and set (e.g. by a SIGINT handler), the loop stops at the next step boundary with
  /// RunStatus::kInterrupted; the data hold the last state, observers get on_finish as usual.
  const std::atomic<bool>* stop = nullptr;
  /// Called with (t, t_end) about every progress_every_seconds of wall time once the run has taken
  /// progress_after_seconds; empty: none.
  std::function<void(double t, double t_end)> progress;
  double progress_after_seconds = 2.0;
  double progress_every_seconds = 0.5;
  /// When non-null, its apply(m, d) runs after the observers' on_start and after every step's observers while the
  /// run is running (sim/perturbation.hpp): the one place where the loop lets a caller change the physics.
  PerturbationSource* perturbation = nullptr;
};

/// The controller's error of the theta channel in the state `d` holds, as the per-phase metrics read it (and the
/// Monitor's wsv_err_theta / kappa_err_theta columns, the same expressions): omega~^d - omega~ (rad, Theorem 1)
/// or kappa_d(l) - kappa_m (rad/m, Theorem 2, from the sensor the law reads). false when the current phase has
/// no working design (then e is untouched).
bool controller_error(const Model& m, const Data& d, double& e);

/// Runs `d` (fresh from make_data, or part-way) to the end of `m`'s phases, or to a failure or a stop request.
/// Sets d.status = kInterrupted on a stop. Never throws for numerical reasons (an observer may throw).
RunSummary run(const Model& m, Data& d, std::span<RunObserver* const> observers, const RunControl& control = {});

}  // namespace tentacle
