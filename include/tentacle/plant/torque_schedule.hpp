#pragma once
/// \file torque_schedule.hpp
/// The open-loop boundary torque tau(t) of a phase (constant, step or ramp), per channel, in N m.
/// Times are relative to the start of the phase.

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

class TorqueSchedule {
 public:
  TorqueSchedule() = default;
  explicit TorqueSchedule(const TorqueScheduleSpec& spec) : spec_(spec) {}
  /// tau of channel ch (0 theta, 1 q) at phase time t (s). kStep switches at t >= at; kRamp is linear
  /// between start and end and constant outside.
  [[nodiscard]] double eval(int ch, double t) const;

 private:
  TorqueScheduleSpec spec_;
};

}  // namespace tentacle
