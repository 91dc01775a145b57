#pragma once
/// \file sim_rig.hpp
/// The simulated rig of `tentacle rig serve`: the scenario's plant (the vertebra chain with its motor, tendons,
/// locks and films, or the distributed plant) and its sensors, run by the offline run loop (sim/run.hpp), with
/// every command taken from a control runtime over UDP (sim/command_source.hpp). It writes the offline run
/// directory (resolved.yaml, timeseries.csv, shapes.csv, summary.json) when given one.
///
/// At every control instant (every period_steps steps, and at each phase's first step) the rig sends a sensor
/// frame (rig/frame_mapping.hpp sense_frame, then the sensor faults) and takes a command:
///   lockstep:  it waits for the command answering this frame (ack_sequence = the frame's sequence), re-sending
///              the frame every 50 ms, up to hello_timeout (--wait); the plant then advances one period. The run is
///              independent of the wall clock: its directory equals `tentacle run`'s bit for bit (summary.json's
///              wall_seconds aside) when the runtime commands what the offline controller would;
///   real time: instant k is due at start + t_k on CLOCK_MONOTONIC; the rig sends the frame then, waits up to
///              half a period for its answer (else keeps the last command: a zero-order hold), and keeps the
///              plant on the wall clock (a period the plant cannot compute in time is counted as an overrun).
/// The rig's own watchdog (both modes): no valid command for `rig_timeout_periods` periods -> zero torque and
/// the SensorFrame flag kSensorRigSafe until a command arrives. A command with kCommandSafe is applied as given
/// and flagged back. When the plant stops (the end of the scenario, or a numerical failure) the rig sends a last
/// frame with kSensorPlantStopped.

#include <atomic>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "tentacle/io/run_writer.hpp"
#include "tentacle/rig/faults.hpp"
#include "tentacle/rig/udp_link.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::rig {

struct SimRigOptions {
  int port = 5005;            ///< UDP port (0: any free one; the rig prints it)
  bool lockstep = false;      ///< lockstep (true) or real time
  FaultSpec faults;           ///< seeded faults (rig/faults.hpp)
  double hello_timeout = 60;  ///< s to wait for the runtime's kHello, and (lockstep) for each command
  int rig_timeout_periods = 10;
  std::string out_dir;        ///< the run directory; empty: none written
  bool force = false;
  const std::atomic<bool>* stop = nullptr;  ///< SIGINT/SIGTERM: the run ends as interrupted, files valid
  /// Called once the socket is bound, with the port (the CLI prints "listening on udp://0.0.0.0:PORT").
  std::function<void(int port)> on_listening;
};

struct SimRigOutcome {
  RunOutcome run;               ///< the run (status, message, summary)
  ServerCounters link;          ///< what the rig's socket counted
  FaultCounters faults;         ///< what the faults did (link and sensor layers)
  std::uint64_t exchanges = 0;  ///< control instants served
  std::uint64_t missed = 0;     ///< instants without a fresh command (held the last one)
  std::uint64_t resent = 0;     ///< lockstep: frames sent again while waiting
  std::uint64_t overruns = 0;   ///< real time: periods the plant finished after their deadline
  std::uint64_t rig_safe_periods = 0;  ///< periods in the safe state (the runtime's safe commands or the rig's own)
  std::uint64_t safe_commands = 0;     ///< commands received with kCommandSafe
};

/// Compiles `spec` (InputError for bad input), binds the port (std::runtime_error naming it when in use), waits
/// for the runtime, runs. `period_steps`: the control period in integrator steps (the runtime's rate).
SimRigOutcome serve_sim_rig(const ScenarioSpec& spec, int period_steps, const SimRigOptions& opts, std::ostream& log);

}  // namespace tentacle::rig
