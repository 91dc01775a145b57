#pragma once
/// \file torque_schedule.hpp
/// The open-loop boundary torque tau(t) of a phase (constant, step or ramp), per channel, in N m.
/// Times are relative to the start of the phase. kHold (hold the last command applied before the phase) is not
/// a function of time: the simulation holds that command (sim/simulation.hpp); eval returns 0 for it.

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

class TorqueSchedule {
 public:
  TorqueSchedule() = default;
  explicit TorqueSchedule(const TorqueScheduleSpec& spec) : spec_(spec) {}
  /// tau of channel ch (0 theta, 1 q) at phase time t (s). kStep switches at t >= at; kRamp is linear
  /// between start and end and constant outside.
  [[nodiscard]] double eval(int ch, double t) const;
  /// True when tau jumps at a phase time in (t0, t1] (a kStep whose `at` lies there and whose values differ):
  /// a multistep integrator must restart after it. Constant and ramp schedules are continuous.
  [[nodiscard]] bool jumps_in(double t0, double t1) const;

 private:
  TorqueScheduleSpec spec_;
};

}  // namespace tentacle
