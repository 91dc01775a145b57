#pragma once
/// \file rig_scenario.hpp
/// What a scenario needs to run on a rig (`tentacle rig serve` and `tentacle rig control` both check it, so the
/// two ends agree): one control rate for every phase, which the integrator step divides, and sampled laws.

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::rig {

/// Sets every phase's controller.rate_hz to `rate_hz` when > 0 (the `--rate` option; open-loop phases too: the
/// runtime commands them at that rate), then checks, adding every problem to `diags` as `field = value: rule`:
///   - the rate: one for all phases with a law (rate_hz, or the phases' common controller.rate_hz), > 0, and
///     1 / (rate dt) a whole number of integrator steps (`--rate` named as the field when given);
///   - every phase's controller: theorem1 or theorem2 with timing sampled, or none (an open-loop phase, commanded
///     by the runtime at the rate); continuous timing and external laws are refused;
///   - rig.safe_state = lock_all needs the chain's pneumatic locks (plant.kind = chain);
///   - a warning when the films are sampled faster than the control rate (the runtime sees one film sample per
///     frame: its film rate estimate then differs from the offline run's).
/// Returns the control period in integrator steps (0 when invalid).
int prepare_rig_scenario(ScenarioSpec& spec, double rate_hz, Diagnostics& diags);

}  // namespace tentacle::rig
