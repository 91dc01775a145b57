#pragma once
/// \file control_runtime.hpp
/// The control runtime of `tentacle rig control`: the scenario's controllers against a rig, with no plant in the
/// process. It runs the offline simulation's own pieces on the rig's frames: the phase schedule and lock commands
/// (sim/simulation.hpp Model), the phase designs (design_phase), the laws and their limits (PhaseController), the
/// film calibration and rate estimate (rig/frame_mapping.hpp FrameReader). Nothing of them is copied.
///
///   auto model = std::make_shared<const Model>(compile(spec));   // after prepare_rig_scenario (rig_scenario.hpp)
///   UdpRigLink link(endpoint, rig_layout(*model));                // or a lab's RigLink
///   ControlRuntime rt(model, period_steps, link, options);
///   RuntimeOutcome out = rt.run("run-dir");                       // the loop, then the files
///
/// The loop, one control instant after another (the instants of the offline run: every period_steps steps and at
/// each phase's first step; instant k at t_k = step_k dt):
///   1. real time: sleep until start + t_k (clock_nanosleep, TIMER_ABSTIME, CLOCK_MONOTONIC) and take the newest
///      frame that arrived; lockstep: wait for the rig's next frame (the rig waits for the answer, so the run does
///      not depend on the wall clock);
///   2. the watchdog (rig.* of the scenario, scenario_spec.hpp RigSpec): no new valid frame for watchdog_periods
///      periods, a corrupt frame (the link rejected one), a frame out of order (older than the newest), a stale
///      frame (real time: one already received, one older than watchdog_periods periods by its one-way delay above
///      the smallest seen, or feedback that lags the commands by more than watchdog_periods + 1 periods in
///      watchdog_periods frames in a row: a delayed link), more than deadline_budget consecutive missed deadlines, a stuck
///      sensor (stuck_frames frames in a row of bit-identical rate readings while the angle samples change, or of a
///      film disagreeing with its span's angle samples by more than max_film_disagreement), a spike (a
///      reading that moves by more than max_reading_step / max_curvature_step in one frame beyond what its rate
///      readings predict; a film's jump itself), a saturated motor (the
///      measured current at >= 95 % of its limit for two frames while the set-point is below 80 % of it), a design that
///      failed, a law that failed (a non-finite command or Controller::failure()), or the rig reporting its own
///      safe state: each puts the runtime in the safe state at once (the command of this very instant), logged with
///      time and cause (RuntimeOutcome::events, summary.json "safety");
///   3. the command: the phase's law on the frame's readings (designed off the loop thread at the phase's first
///      instant from that frame's angle samples: in lockstep the loop waits for it, in real time it holds the last
///      command until the design is ready), an open-loop phase's torque (its schedule at t_k, or the held command),
///      the phase's segment pressures; in the safe state rig.safe_state instead (zero_current: zero torque and
///      current; lock_all: that and every segment at plant.chain.pneumatic.max_pressure; hold_torque: the last
///      command before the safe state). Then the limits, whatever the law computed: the phase's torque and rate
///      limits (inside PhaseController), the motor current set-point clamped to rig.current_limit (or the motor's)
///      with the torque clamped to match, pressures clamped to [0, max_pressure];
///   4. send it, push the period's record (frame, command, timing) into a lock-free ring: a writer thread writes
///      the files. The loop allocates nothing, takes no lock and does no file I/O.
/// While safe, the valves hold the pressures of the moment the safe state began (lock_all: all at max_pressure),
/// whatever the phase schedule commands next. Recovery from the safe state: rig.recovery = resume gives the law
/// back after rig.recovery_periods instants with nothing wrong (its rate limit starting from the safe command);
/// stay_safe keeps the safe command until the end. A restart of either end is not recovered from: the runtime
/// refuses a real-time rig already more than 1 s into its run, and a rig that restarts mid-run is seen as
/// frames lost (no_frame) and old sequence numbers (out of order). SIGINT/SIGTERM (RuntimeOptions::stop) sends
/// the safe command (with kCommandFinal) and ends the loop; the files are written either way.
///
/// The run directory (published atomically, io/output_directory.hpp): resolved.yaml; timeseries.csv, one row per
/// instant: the frame received (the offline column names: y<i>_<ch>, yrate<i>_<ch>, kappa_m_<ch>, film<k>_kappa,
/// film<k>_kappa_rate, film<k>_counts, current_<ch>, pressure<k>) and the command sent (tau_cmd_<ch>, current_cmd_<ch>,
/// pressure_cmd<k>, safe); timing.csv, one row per instant (wake jitter, compute time, round trip); summary.json:
/// status, safety events, the timing record (jitter p50/p99/max, missed deadlines, round-trip latency, packets
/// lost, late, duplicated, reordered, corrupt), the link's counters, the real-time setup and its warnings.

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tentacle/rig/rig_link.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle::rig {

/// Why the runtime went to its safe state (summary.json "cause": the snake-case name of to_string).
enum class SafeCause {
  kNoFrame, kCorrupt, kOutOfOrder, kStale, kDeadlines, kStuck, kSpike, kMotorSaturated, kDesignFailed,
  kControllerFailed, kRigSafe, kInterrupted, kResumed
};
const char* to_string(SafeCause c);

/// One entry of the safety log.
struct SafetyEvent {
  double t = 0.0;             ///< the instant's time, s
  std::int64_t instant = 0;   ///< index of the control instant
  SafeCause cause = SafeCause::kNoFrame;
  double value = 0.0;         ///< what tripped it: periods without a frame, the jump, the current, ...
};

struct RuntimeOptions {
  double connect_timeout = 10.0;  ///< s for the handshake
  bool realtime_scheduling = true;  ///< ask for SCHED_FIFO and mlockall (real-time mode; warnings if refused)
  const std::atomic<bool>* stop = nullptr;  ///< SIGINT/SIGTERM: safe command, then the files
  bool force = false;             ///< replace an earlier run directory
  std::size_t ring_rows = 1u << 14;  ///< rows the ring holds before the loop drops records (counted)
};

/// A duration's distribution, ns.
struct TimingSummary {
  std::uint64_t count = 0;
  double p50 = 0.0, p99 = 0.0, max = 0.0, mean = 0.0;
};

struct RuntimeOutcome {
  std::string status;        ///< "ok" (every instant commanded, never safe; in real time: up to the rig's plant's
                             ///< end, which may come a few periods before the runtime's last instant), "safe" (ended in or passed through the
                             ///< safe state), "interrupted", "rig_stopped" (the rig's plant stopped early),
                             ///< "link_failed" (no handshake)
  std::string message;
  int exit_code = 0;         ///< 0 ok, 1 otherwise
  bool lockstep = false;
  std::int64_t instants = 0; ///< instants commanded
  double t_end = 0.0;        ///< s, the last instant's time
  std::vector<SafetyEvent> events;
  std::int64_t safe_instants = 0, design_hold_instants = 0;
  TimingSummary jitter, compute, round_trip;
  std::uint64_t missed_deadlines = 0, frames = 0, lost = 0, late = 0, duplicated = 0, reordered = 0, corrupt = 0,
                rejected = 0, records_dropped = 0;
  LinkCounters link;
  std::vector<std::string> warnings;  ///< the real-time setup's refusals
  std::string summary_json;
};

class ControlRuntime {
 public:
  /// `model`: compiled from a spec that passed prepare_rig_scenario; `period_steps` its result. The link must
  /// outlive the runtime.
  ControlRuntime(std::shared_ptr<const Model> model, int period_steps, RigLink& link, RuntimeOptions options = {});
  ~ControlRuntime();
  ControlRuntime(const ControlRuntime&) = delete;
  ControlRuntime& operator=(const ControlRuntime&) = delete;
  /// Connects, runs every instant (or until stopped), writes `out_dir` (empty: no files). Throws OutputError when
  /// the directory is refused (before connecting) or cannot be written.
  RuntimeOutcome run(const std::filesystem::path& out_dir);
  /// One period's sense + control work on a frame, as the loop does it (for benchmarks): readings, watchdog
  /// checks, the first phase's law, limits, the command filled. The first call designs the first phase from the
  /// frame's angle samples (allocating); later calls allocate nothing. Not with run().
  void control_once(const SensorFrame& f, CommandFrame& c) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tentacle::rig
