#include "tentacle/rig/rig_scenario.hpp"

#include <cmath>
#include <string>

#include "tentacle/scenario/enum_names.hpp"

namespace tentacle::rig {

int prepare_rig_scenario(ScenarioSpec& spec, double rate_hz, Diagnostics& diags) {
  const bool given = rate_hz > 0.0;
  if (!(std::isfinite(rate_hz) && rate_hz >= 0.0)) {
    diags.add("--rate", format_number(rate_hz), "must be > 0 Hz");
    return 0;
  }
  double rate = rate_hz;
  bool ok = true;
  for (std::size_t p = 0; p < spec.phases.size(); ++p) {
    ControllerSpec& c = spec.phases[p].controller;
    const std::string field = "phases[" + std::to_string(p) + "].controller";
    if (given) c.rate_hz = rate_hz;
    if (c.kind == ControllerKind::kExternal) {
      diags.add(field + ".kind", "external",
                "the rig runtime runs the scenario's laws (theorem1, theorem2) or open-loop phases (none)");
      ok = false;
      continue;
    }
    if (c.kind == ControllerKind::kNone) continue;
    if (c.timing != ControlTiming::kSampled) {
      diags.add(field + ".timing", std::string(enum_name(c.timing)), "must be sampled on a rig (a digital loop)");
      ok = false;
    }
    if (!given) {
      if (rate == 0.0) {
        rate = c.rate_hz;
      } else if (c.rate_hz != rate) {
        diags.add(field + ".rate_hz", format_number(c.rate_hz),
                  "must equal the other phases' rate (" + format_number(rate) +
                      " Hz): the rig runs one rate (or give --rate)");
        ok = false;
      }
    }
  }
  if (rate == 0.0) rate = spec.controller.rate_hz;  // open loop only: the scenario's default rate
  if (spec.rig.safe_state == RigSpec::SafeState::kLockAll && spec.plant.kind != PlantKind::kChain) {
    diags.add("rig.safe_state", "lock_all", "needs the chain's pneumatic locks (plant.kind = chain)");
    ok = false;
  }
  const double dt = spec.integrator.dt;
  const std::string rate_field = given ? "--rate" : "controller.rate_hz";
  if (!(std::isfinite(rate) && rate > 0.0)) {
    diags.add(rate_field, format_number(rate), "must be > 0 Hz");
    return 0;
  }
  const double steps = 1.0 / (rate * dt);
  const double whole = std::round(steps);
  if (!(whole >= 1.0 && std::abs(steps - whole) <= 1e-9 * whole)) {
    diags.add(rate_field, format_number(rate),
              "the period 1/rate must be a whole number of integrator steps (integrator.dt = " + format_number(dt) +
                  " s: 1/(rate dt) = " + format_number(steps) + ")");
    return 0;
  }
  const bool motor = spec.plant.kind == PlantKind::kChain && spec.plant.chain.actuator == ChainActuator::kTendonMotor;
  if (spec.rig.current_limit > 0.0 && !motor)
    diags.add_warning("rig.current_limit", format_number(spec.rig.current_limit),
                      spec.plant.kind == PlantKind::kChain
                          ? "no motor (plant.chain.actuator is not tendon_motor): it bounds the torque through the "
                            "motor spec's gearing, and the commands' current set-points stay 0"
                          : "the distributed plant has no motor: ignored");
  const double film_rate = spec.sensors.film.sampling.rate_hz;
  const double film_steps = film_rate > 0.0 ? std::max(1.0, std::round(1.0 / (film_rate * dt))) : 1.0;
  if (spec.plant.kind == PlantKind::kChain && film_steps < whole)
    diags.add_warning("sensors.film.sampling.rate_hz", format_number(film_rate),
                      "the films are sampled faster than the control rate (" + format_number(rate) +
                          " Hz): the runtime sees one film sample per frame, so its film rate estimate differs from "
                          "the offline run's (set it to the control rate for a run that matches)");
  return ok ? static_cast<int>(whole) : 0;
}

}  // namespace tentacle::rig
