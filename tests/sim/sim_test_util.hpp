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
