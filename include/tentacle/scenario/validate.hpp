#pragma once
/// \file validate.hpp
/// The semantic rules of a scenario, all checked at once (plain C++, no YAML).
///
/// `validate(spec)` never throws and never stops at the first problem: it returns every broken rule
/// as `field = value: rule`, the field named as in the scenario file (`plant.theta.EI`,
/// `phases[1].duration`, `phases[0].controller.k1[0]`), the value in shortest round-trip form
/// (format_number). An empty result means `compile()` may be called.
///
/// Rule groups (spec section in brackets):
/// - finiteness: every real number anywhere must be finite ("must be finite"), and 0 or of magnitude
///   in [1e-30, 1e+30] (beyond, products such as pi^2 / width^2 or a direction's squared norm over- or
///   underflow); the other rules skip such values, so each bad number is reported once. Every string
///   (name, description, phase names) must be valid UTF-8.
/// - plant [§1, §3]: length > 0; dimension 2 or 3; c_sign +1 or -1 (sigma_C of §3.1); I_rho, EI > 0;
///   b, c, rho_b, g, area >= 0; nodes in [8, limits.max_nodes]; vertebrae >= 1; segments non-empty, > 0,
///   strictly increasing, the last equal to length (relative 1e-12), each on a grid node
///   (s_k * nodes / length an integer within an absolute 1e-9); kind chain is not available yet (issue 4).
/// - initial shape: mode >= 1; table s strictly increasing (>= 2 points) covering [0, l], theta the
///   size of s, q empty or the size of s.
/// - integrator: dt > 0, max_angle > 0.
/// - phases: at least one; duration > 0 and an integer multiple of dt (relative 1e-9); locked
///   indices in 1..K, no repeats, forming a proximal run (1..m), a distal run (m..K) or all K
///   segments (§3.3); torque step `at` >= 0, ramp end > start.
/// - output: sample_every >= 0 and, when > 0, a multiple of dt; snapshot_every >= 0; snapshots in
///   [0, total duration].
/// - sampling (both sensors): rate_hz >= 0 and, when > 0, the period 1/rate_hz a multiple of dt;
///   delay >= 0 and a multiple of dt; noise_std, rate_noise_std, quantization >= 0.
/// - angle network [§4.1], when enabled (a disabled network is not compiled, so not checked): positions
///   non-empty (at most limits.max_sensors), in [0, l], strictly increasing; width >= l / nodes (one
///   grid interval) with Lambda = pi^2 / width^2 a normal number; some support must reach the tip (|l - xi_i| < width/2),
///   else chi(l) = 0 and law (4.2) is undefined. Tip curvature [§4.2]: length in [0, l].
/// - chain: links <= limits.max_links (before the chain's own rules); gravity_direction with a squared
///   norm that neither overflows nor underflows.
/// - world: cylinder.radius >= 0.
/// - limits (docs/input_limits.md), all in [1, 2^53]: the total steps sum(duration / dt) <= max_steps;
///   every period in steps (sample_every, snapshot_every, sensor 1/rate_hz and delay, sampled control
///   1/rate_hz) <= min(max_steps, 2^31 - 1); timeseries rows <= max_rows; shapes rows (snapshots x
///   (max(nodes, links) + 1)) <= max_snapshot_rows; phases <= max_phases; phases x sensors x (nodes + 1)
///   <= max_sensor_weights. Counts are computed in double and compared before any integer conversion.
/// - controller, the scenario-level one and each phase's merged one [§6, §7]: k1, k2 >= 0;
///   rate_hz > 0 and 1/rate_hz a multiple of dt, only where a sampled controller uses it (kind theorem1/2
///   with timing sampled, or external); kind external runs sampled (timing sampled) and, unless
///   ValidateOptions::external_controllers, is an error (the command line cannot supply the law); torque_limit,
///   torque_rate_limit, M >= 0; theorem1 needs the angle network enabled, theorem2 the tip
///   curvature sensor; timing continuous needs the sensor it uses ideal (rate 0, no delay, noise or
///   quantisation) and no torque limits; theorem1 targets: vertebrae theta non-empty (q empty or
///   the same size), table as for the initial shape.
/// A phase's controller problem that it only inherits (same rule, same value as under
/// `controller.`) is reported once, under `controller.`.

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// Who runs the scenario: the C++ API can supply the laws of controller.kind = external (sim/simulation.hpp,
/// ExternalControllers); the command line cannot, so by default kind external is an input error.
struct ValidateOptions {
  bool external_controllers = false;  ///< the caller supplies a Controller for each phase of kind external
};

/// Every semantic problem of `spec`; empty when it is valid.
Diagnostics validate(const ScenarioSpec& spec);

/// The lock-pattern rule (spec §3.3), shared with compile_distributed: indices in 1..n_segments, no repeats, and
/// a proximal run, a distal run or all (one free interval). Problems are named `field` / `field[j]`.
void check_lock_pattern(Diagnostics& d, const std::string& field, const std::vector<int>& locked, int n_segments);
Diagnostics validate(const ScenarioSpec& spec, const ValidateOptions& options);

}  // namespace tentacle
