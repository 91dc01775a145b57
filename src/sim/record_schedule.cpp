#include "tentacle/sim/record_schedule.hpp"

#include <algorithm>
#include <cmath>

#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {

RecordSchedule::RecordSchedule(const ScenarioSpec& spec, const Model& model) : total_steps_(model.total_steps) {
  const double dt = spec.integrator.dt;
  every_ = spec.output.sample_every > 0 ? std::max(1LL, std::llround(spec.output.sample_every / dt)) : 1;
  for (double t : spec.output.snapshots) snaps_.push_back(std::llround(t / dt));
  if (spec.output.snapshot_every > 0) {
    const long long k = std::max(1LL, std::llround(spec.output.snapshot_every / dt));
    for (long long s = 0; s <= model.total_steps; s += k) snaps_.push_back(s);
  }
  std::sort(snaps_.begin(), snaps_.end());
  snaps_.erase(std::unique(snaps_.begin(), snaps_.end()), snaps_.end());
}

bool RecordSchedule::snapshot_due(long long k) noexcept {
  bool due = false;
  while (next_ < snaps_.size() && snaps_[next_] <= k) {
    if (snaps_[next_] == k) due = true;
    ++next_;
  }
  return due;
}

}  // namespace tentacle
