// Perturbations of a run between steps (sim/perturbation.hpp).
#include "tentacle/sim/perturbation.hpp"

#include <cmath>

#include "pipeline.hpp"
#include "tentacle/core/diagnostics.hpp"
#include "tentacle/plant/loads.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {

namespace {

PerturbResult refuse(std::string message) { return {false, std::move(message)}; }

[[gnu::cold]] PerturbResult stopped(const Data& d) {
  return refuse(std::string("the run has stopped (") + to_string(d.status) + ")");
}

// world_R_base of the plant simulated
Eigen::Matrix3d base_rotation(const Model& m) {
  return m.is_chain ? m.chain.geometry.base_rotation : m.plant.base_rotation;
}

}  // namespace

PerturbResult set_tip_force(const Model& m, Data& d, const Eigen::Vector3d& f) {
  if (d.status != RunStatus::kRunning) return stopped(d);
  if (!f.allFinite())
    return refuse("push: the force must be finite, got (" + format_number(f(0)) + ", " + format_number(f(1)) + ", " +
                  format_number(f(2)) + ") N");
  const Eigen::Vector3d base = base_rotation(m).transpose() * f;
  if (m.is_chain) d.chain_input.tip_force = base;
  else d.plant.tip_force = base;
  return {};
}

Eigen::Vector3d tip_force(const Model& m, const Data& d) {
  return base_rotation(m) * (m.is_chain ? d.chain_input.tip_force : d.plant.tip_force);
}

PerturbResult set_target(const Model& m, Data& d, const Channels& kappa) {
  if (d.status != RunStatus::kRunning) return stopped(d);
  if (!std::isfinite(kappa[0]) || !std::isfinite(kappa[1]))
    return refuse("target: kappa must be finite, got (" + format_number(kappa[0]) + ", " + format_number(kappa[1]) +
                  ") rad/m");
  const PhaseModel& ph = m.phases[static_cast<std::size_t>(d.phase)];
  ControllerSpec c = ph.spec.controller;
  const std::string where = "target: phase '" + ph.spec.name + "'";
  switch (c.kind) {
    case ControllerKind::kTheorem2:
      c.kappa_tip[0] = kappa[0];
      if (m.plant.n_channels > 1) c.kappa_tip[1] = kappa[1];  // a planar arm's unused channel stays the phase's
      break;
    case ControllerKind::kTheorem1:
      if (c.target.kind != TargetShapeSpec::Kind::kConstantCurvature)
        return refuse(where + " has a theorem1 controller whose target is not a constant curvature "
                              "(target.kind = constant_curvature takes a new kappa)");
      c.target.kappa[0] = kappa[0];
      if (m.plant.n_channels > 1) c.target.kappa[1] = kappa[1];
      break;
    case ControllerKind::kNone:
      return refuse(where + " is open loop (controller.kind = none): it has no target curvature");
    case ControllerKind::kExternal:
      return refuse(where + " has an external controller: its target is the caller's");
  }
  std::string why;
  if (!internal::redesign_phase(m, d, c, why)) return refuse(where + ": the redesign failed: " + why);
  return {};
}

PerturbResult set_segment_lock(const Model& m, Data& d, int segment, bool locked) {
  if (d.status != RunStatus::kRunning) return stopped(d);
  const int n = static_cast<int>(m.spec.plant.segments.size());
  const char* verb = locked ? "lock" : "unlock";
  if (segment < 1 || segment > n)
    return refuse(std::string(verb) + ": segment must be in 1.." + std::to_string(n) + ", got " +
                  std::to_string(segment));
  if (!m.is_chain)
    return refuse(std::string(verb) +
                  ": the distributed plant locks segments by the phases' lock layouts (compiled with the model); "
                  "live locking needs plant.kind = chain");
  d.chain_input.pressure[static_cast<std::size_t>(segment - 1)] =
      locked ? m.spec.plant.chain.pneumatic.max_pressure : 0.0;
  return {};
}

}  // namespace tentacle
