#pragma once
// Shared helpers of the simulation tests: load a scenario file of the repository, run it in memory.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle::testing {

inline ScenarioSpec load_repo_scenario(const std::string& rel, const std::vector<std::string>& overrides = {}) {
  Diagnostics diags;
  ScenarioSpec s = load_scenario_file(std::string(TENTACLE_SOURCE_DIR) + "/" + rel, overrides, diags);
  EXPECT_TRUE(diags.ok()) << diags.to_string();
  return s;
}

/// Two external-controller phases at 500 Hz (dt 0.5 ms) whose boundary, t = 10.5 ms, falls between the control
/// and sensor sample instants (every 2 ms): the phase change sits off the sampling grid.
inline Model two_phase_off_grid_model() {
  const char* yaml = R"yaml(name: two_phases
integrator: {dt: 5.0e-4}
sensors:
  angle_network: {positions: [0.0, 0.5, 1.0], width: 0.12012, sampling: {rate_hz: 500}}
controller: {kind: external, rate_hz: 500}
phases:
  - {name: a, duration: 0.0105}
  - {name: b, duration: 0.0095}
)yaml";
  Diagnostics diags;
  const ScenarioSpec s = parse_scenario(yaml, {}, diags);
  EXPECT_TRUE(diags.ok()) << diags.to_string();
  return compile(s);
}

/// Runs to the end, calling `each` after every step; returns the final status.
inline RunStatus run_all(const Model& m, Data& d, const std::function<void(const Data&)>& each = {}) {
  while (step(m, d) == RunStatus::kRunning)
    if (each) each(d);
  if (each && d.status == RunStatus::kFinished) each(d);
  return d.status;
}

/// The true weighted-state error omega~^d - omega~ of channel ch in the current phase.
inline double wsv_error(const Model& m, const Data& d, int ch = 0) {
  const PhaseModel& ph = m.phases[d.phase];
  return d.designs.back().t1.gains.wsv_d[ch] - ph.network.wsv.dot(d.plant.w[ch]);
}

}  // namespace tentacle::testing
