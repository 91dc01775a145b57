#include "tentacle/plant/torque_schedule.hpp"

namespace tentacle {

double TorqueSchedule::eval(int ch, double t) const {
  switch (spec_.kind) {
    case TorqueScheduleSpec::Kind::kConstant:
      return spec_.value[ch];
    case TorqueScheduleSpec::Kind::kStep:
      return t >= spec_.at ? spec_.after[ch] : spec_.before[ch];
    case TorqueScheduleSpec::Kind::kHold:  // the simulation holds the last command itself (simulation.hpp)
      return 0.0;
    case TorqueScheduleSpec::Kind::kRamp: {
      if (t <= spec_.start) return spec_.from[ch];
      if (t >= spec_.end) return spec_.to[ch];
      const double f = (t - spec_.start) / (spec_.end - spec_.start);
      return spec_.from[ch] + f * (spec_.to[ch] - spec_.from[ch]);
    }
  }
  return 0.0;
}

bool TorqueSchedule::jumps_in(double t0, double t1) const {
  if (spec_.kind != TorqueScheduleSpec::Kind::kStep || spec_.before == spec_.after) return false;
  return t0 < spec_.at && spec_.at <= t1;
}

}  // namespace tentacle
