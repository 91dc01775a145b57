#pragma once
// Shared helpers of the tentacle subcommands: loading a scenario (file or embedded default) with
// overrides and validation, and the exit-code convention (0 ok, 1 numerical failure / conditions fail,
// 2 invalid input or usage).
#include <optional>
#include <string>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitInvalid = 2;

/// Loads and validates; prints every problem to stderr and returns nullopt when invalid.
std::optional<ScenarioSpec> load_valid_scenario(const std::string& path, const std::vector<std::string>& overrides);

/// check-gains: prints the certificates; 0 when the corrected conditions hold, 1 when not, 2 on bad input.
int check_gains_command(const std::string& path, const std::vector<std::string>& sets, bool json,
                        std::optional<double> synth_gamma);

/// Runs the plot script on a run directory; returns its exit code.
int run_plot_script(const std::string& run_dir);

}  // namespace tentacle::cli
