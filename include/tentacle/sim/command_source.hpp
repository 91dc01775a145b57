#pragma once
/// \file command_source.hpp
/// Where a run's commands come from when they do not come from its phases' laws: the simulated rig of
/// `tentacle rig serve` (rig/sim_rig.hpp) takes them from a control runtime over a link, so that the plant, its
/// sensors and the run directory are the offline simulation's while the controller runs in another process.
///
///   Data d = make_data(model);
///   attach_command_source(d, &source, period_steps);          // sim/simulation.hpp
///   run(model, d, observers);                                  // every command now comes from `source`
///
/// With a source attached, step() asks it for the command at the instants k % period_steps == 0 and at the first
/// step of every phase (the instants of a sampled controller, sim/simulation.hpp step 2), whatever the phase's
/// controller (a law, an open-loop schedule, a held torque or a continuous law: the source replaces all of them),
/// after the phase bookkeeping and with the readings of the current state. The command is held until the next
/// instant (zero-order hold). No limits are applied to it: what the source returns is what the actuators get
/// (limits are the commanding side's, rig/control_runtime.hpp). The phases' designs still happen (their records
/// and the run summary are the offline run's).

#include <span>
#include <string_view>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

struct Model;
struct Data;

class CommandSource {
 public:
  virtual ~CommandSource() = default;
  /// The command from step d.step on: `tau` (N m, per channel; the previous command on entry) and, on the chain,
  /// the segments' pressure commands `pressure` (Pa, n_segments; the previous commands on entry, the phase's at a
  /// phase's first step; empty on the distributed plant). Return false to end the run (status kInterrupted,
  /// message "the command source stopped at t = ... s: <stop_reason()>"), nothing applied. Must not allocate.
  virtual bool command(const Model& m, const Data& d, Channels& tau, std::span<double> pressure) noexcept = 0;
  /// Why command() returned false (valid until the next call).
  [[nodiscard]] virtual std::string_view stop_reason() const { return {}; }
};

}  // namespace tentacle
