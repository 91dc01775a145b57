#pragma once
/// \file spec_fields.hpp
/// The one list of the scenario spec's fields and their file keys (Drake-style `Serialize`).
///
/// `describe(v, s)` calls the visitor `v` once per field of `s`, in file order, with the key used in
/// scenario files (the struct field name, snake case as declared). Everything that must know every
/// field walks this list instead of spelling the fields again: the YAML reader and writer
/// (io/scenario_yaml.hpp), the override path checker, and the "must be finite" sweep of validate().
/// A field added to scenario_spec.hpp must be added here, and nowhere else.
///
/// The visitor provides (S is the struct type, const or not):
///   v.value(key, x)      a leaf: double, int, unsigned long long, bool, std::string, Channels,
///                        std::vector<double>, std::vector<int>, or a NamedEnum (enum_names.hpp);
///   v.section(key, sub)  a nested struct; the visitor recurses with describe(child_visitor, sub);
///   v.list(key, items)   a list of structs: `phases` (std::vector<PhaseSpec>), `loads`
///                        (std::vector<LoadSpec>) and `world.objects` (std::vector<WorldObjectSpec>);
///   retired(v, key, use) a key that was removed: calls v.retired(key, use) if the visitor has it
///                        (the reader: an error naming `use`, the field that replaced it; the
///                        override path checker: a known leaf, so the reader reports it); others skip.
/// Plain C++, no YAML, so validate() (scenario layer) can use it as well.

#include <concepts>
#include <string_view>
#include <type_traits>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// A removed key (see the file comment): only visitors with a retired(key, use) member see it.
template <class V>
void retired(V& v, std::string_view key, std::string_view use) {
  if constexpr (requires { v.retired(key, use); }) v.retired(key, use);
}

/// S is T or const T: one describe() serves readers (mutable) and writers (const).
template <class S, class T>
concept SpecOf = std::same_as<std::remove_const_t<S>, T>;

template <class V, SpecOf<ChannelParams> S>
void describe(V& v, S& p) {
  v.value("I_rho", p.I_rho);
  v.value("EI", p.EI);
  v.value("b", p.b);
  v.value("c", p.c);
}

template <class V, SpecOf<InitialShapeSpec> S>
void describe(V& v, S& p) {
  v.value("kind", p.kind);
  v.value("kappa", p.kappa);
  v.value("mode", p.mode);
  v.value("amplitude", p.amplitude);
  v.value("s", p.s);
  v.value("theta", p.theta);
  v.value("q", p.q);
}

template <class V, SpecOf<ChainPneumaticSpec> S>
void describe(V& v, S& p) {
  v.value("time_constant", p.time_constant);
  v.value("max_pressure", p.max_pressure);
  v.value("piston_area", p.piston_area);
  v.value("spring_preload", p.spring_preload);
  v.value("friction_radius", p.friction_radius);
  v.value("mu_static", p.mu_static);
  v.value("mu_kinetic", p.mu_kinetic);
}

template <class V, SpecOf<ChainTendonSpec> S>
void describe(V& v, S& p) {
  v.value("cable_radius", p.cable_radius);
  v.value("pretension", p.pretension);
}

template <class V, SpecOf<ChainMotorSpec> S>
void describe(V& v, S& p) {
  v.value("torque_constant", p.torque_constant);
  v.value("gear_ratio", p.gear_ratio);
  v.value("pulley_radius", p.pulley_radius);
  v.value("current_limit", p.current_limit);
  v.value("electrical_time_constant", p.electrical_time_constant);
  v.value("coulomb_friction", p.coulomb_friction);
  v.value("viscous_friction", p.viscous_friction);
  v.value("friction_velocity", p.friction_velocity);
}

template <class V, SpecOf<ChainThickFilmSpec> S>
void describe(V& v, S& p) {
  v.value("length", p.length);
  v.value("r0", p.r0);
  v.value("beta", p.beta);
  v.value("excitation", p.excitation);
  v.value("gain", p.gain);
  v.value("adc_range", p.adc_range);
  v.value("adc_bits", p.adc_bits);
}

template <class V, SpecOf<ChainIntegratorSpec> S>
void describe(V& v, S& p) {
  v.value("theta", p.theta);
  v.value("max_substep", p.max_substep);
  v.value("max_iterations", p.max_iterations);
  v.value("tolerance", p.tolerance);
  v.value("max_halvings", p.max_halvings);
}

template <class V, SpecOf<ChainSpec> S>
void describe(V& v, S& p) {
  retired(v, "links", "plant.vertebrae");  // one field for both plants (chain_spec() fills links)
  v.value("joint_dofs", p.joint_dofs);
  retired(v, "linear_density", "plant.rho_b");
  v.value("vertebra_radius", p.vertebra_radius);
  v.value("gap", p.gap);
  v.value("tip_mass", p.tip_mass);
  v.value("joint_springs", p.joint_springs);
  v.value("EI", p.EI);
  v.value("joint_stiffness", p.joint_stiffness);
  v.value("GJ", p.GJ);
  v.value("joint_damping", p.joint_damping);
  v.value("drag", p.drag);
  v.value("actuator", p.actuator);
  v.section("pneumatic", p.pneumatic);
  v.section("tendon", p.tendon);
  v.section("motor", p.motor);
  v.section("film", p.film);
  v.section("integrator", p.integrator);
  v.value("gravity_direction", p.gravity_direction);
  retired(v, "base_position", "plant.base_pose.position");
  retired(v, "base_rotation", "plant.base_pose.rotation");
}

template <class V, SpecOf<BasePoseSpec> S>
void describe(V& v, S& p) {
  v.value("position", p.position);
  v.value("rotation", p.rotation);
}

template <class V, SpecOf<PlantSpec> S>
void describe(V& v, S& p) {
  v.value("kind", p.kind);
  v.value("length", p.length);
  v.value("dimension", p.dimension);
  v.value("base", p.base);
  v.value("c_sign", p.c_sign);
  v.value("gravity", p.gravity);
  v.section("theta", p.theta);
  v.section("q", p.q);
  v.value("rho_b", p.rho_b);
  v.value("g", p.g);
  v.value("area", p.area);
  v.value("segments", p.segments);
  v.value("vertebrae", p.vertebrae);
  v.value("nodes", p.nodes);
  v.section("initial", p.initial);
  v.section("chain", p.chain);
  v.section("base_pose", p.base_pose);
}

template <class V, SpecOf<IntegratorSpec> S>
void describe(V& v, S& p) {
  v.value("scheme", p.scheme);
  v.value("dt", p.dt);
  v.value("max_angle", p.max_angle);
}

template <class V, SpecOf<SamplingSpec> S>
void describe(V& v, S& p) {
  v.value("rate_hz", p.rate_hz);
  v.value("delay", p.delay);
  v.value("noise_std", p.noise_std);
  v.value("rate_noise_std", p.rate_noise_std);
  v.value("quantization", p.quantization);
}

template <class V, SpecOf<AngleNetworkSpec> S>
void describe(V& v, S& p) {
  v.value("enabled", p.enabled);
  v.value("positions", p.positions);
  v.value("width", p.width);
  v.value("reading", p.reading);
  v.section("sampling", p.sampling);
}

template <class V, SpecOf<TipCurvatureSpec> S>
void describe(V& v, S& p) {
  v.value("enabled", p.enabled);
  v.value("length", p.length);
  v.section("sampling", p.sampling);
}

template <class V, SpecOf<FilmSensorSpec> S>
void describe(V& v, S& p) {
  v.value("rate_filter", p.rate_filter);
  v.section("sampling", p.sampling);
}

template <class V, SpecOf<SensorsSpec> S>
void describe(V& v, S& p) {
  v.section("angle_network", p.angle_network);
  v.section("tip_curvature", p.tip_curvature);
  v.section("film", p.film);
}

template <class V, SpecOf<TargetShapeSpec> S>
void describe(V& v, S& p) {
  v.value("kind", p.kind);
  v.value("kappa", p.kappa);
  v.value("relative", p.relative);
  v.value("theta", p.theta);
  v.value("q", p.q);
  v.value("s", p.s);
}

template <class V, SpecOf<ControllerSpec> S>
void describe(V& v, S& p) {
  v.value("kind", p.kind);
  v.value("k1", p.k1);
  v.value("k2", p.k2);
  v.section("target", p.target);
  v.value("desired", p.desired);
  v.value("network", p.network);
  v.value("kappa_tip", p.kappa_tip);
  v.value("tau_desired", p.tau_desired);
  v.value("film_segment", p.film_segment);
  v.value("timing", p.timing);
  v.value("rate_hz", p.rate_hz);
  v.value("torque_limit", p.torque_limit);
  v.value("torque_rate_limit", p.torque_rate_limit);
  v.value("M", p.M);
}

template <class V, SpecOf<TorqueScheduleSpec> S>
void describe(V& v, S& p) {
  v.value("kind", p.kind);
  v.value("value", p.value);
  v.value("at", p.at);
  v.value("before", p.before);
  v.value("after", p.after);
  v.value("start", p.start);
  v.value("end", p.end);
  v.value("from", p.from);
  v.value("to", p.to);
}

/// `controller` holds the merged result (scenario-level controller with this phase's keys on top).
template <class V, SpecOf<PhaseSpec> S>
void describe(V& v, S& p) {
  v.value("name", p.name);
  v.value("duration", p.duration);
  v.value("locked", p.locked);
  v.value("pressure", p.pressure);
  v.section("torque", p.torque);
  v.section("controller", p.controller);
}

template <class V, SpecOf<OutputSpec> S>
void describe(V& v, S& p) {
  v.value("sample_every", p.sample_every);
  v.value("snapshots", p.snapshots);
  v.value("snapshot_every", p.snapshot_every);
  v.value("timeseries", p.timeseries);
  retired(v, "cylinder_radius", "world.cylinder.radius");  // world geometry, not an output option
}

template <class V, SpecOf<CylinderSpec> S>
void describe(V& v, S& p) {
  v.value("radius", p.radius);
}

template <class V, SpecOf<WorldObjectSpec> S>
void describe(V& v, S& p) {
  v.value("kind", p.kind);
  v.value("name", p.name);
  v.value("point", p.point);
  v.value("normal", p.normal);
  v.value("axis", p.axis);
  v.value("radius", p.radius);
  v.value("length", p.length);
  v.value("friction", p.friction);
  v.value("contact", p.contact);
}

template <class V, SpecOf<ContactSpec> S>
void describe(V& v, S& p) {
  v.value("max_iterations", p.max_iterations);
  v.value("tolerance", p.tolerance);
  v.value("drift_rate", p.drift_rate);
  v.value("margin", p.margin);
  v.value("arm_radius", p.arm_radius);
}

template <class V, SpecOf<WorldSpec> S>
void describe(V& v, S& p) {
  v.section("cylinder", p.cylinder);
  v.list("objects", p.objects);
  v.section("contact", p.contact);
}

template <class V, SpecOf<LimitsSpec> S>
void describe(V& v, S& p) {
  v.value("max_steps", p.max_steps);
  v.value("max_rows", p.max_rows);
  v.value("max_snapshot_rows", p.max_snapshot_rows);
  v.value("max_nodes", p.max_nodes);
  v.value("max_links", p.max_links);
  v.value("max_phases", p.max_phases);
  v.value("max_sensors", p.max_sensors);
  v.value("max_sensor_weights", p.max_sensor_weights);
}

template <class V, SpecOf<LoadSpec> S>
void describe(V& v, S& p) {
  v.value("kind", p.kind);
  v.value("s", p.s);
  v.value("s_begin", p.s_begin);
  v.value("s_end", p.s_end);
  v.value("force", p.force);
}

template <class V, SpecOf<RigSpec> S>
void describe(V& v, S& p) {
  v.value("watchdog_periods", p.watchdog_periods);
  v.value("safe_state", p.safe_state);
  v.value("recovery", p.recovery);
  v.value("recovery_periods", p.recovery_periods);
  v.value("deadline_budget", p.deadline_budget);
  v.value("stuck_frames", p.stuck_frames);
  v.value("max_film_disagreement", p.max_film_disagreement);
  v.value("max_reading_step", p.max_reading_step);
  v.value("max_curvature_step", p.max_curvature_step);
  v.value("current_limit", p.current_limit);
  v.value("lockstep_timeout", p.lockstep_timeout);
}

template <class V, SpecOf<ScenarioSpec> S>
void describe(V& v, S& p) {
  v.value("name", p.name);
  v.value("description", p.description);
  v.value("seed", p.seed);
  v.section("plant", p.plant);
  v.section("integrator", p.integrator);
  v.section("sensors", p.sensors);
  v.section("controller", p.controller);
  v.list("phases", p.phases);
  v.section("output", p.output);
  v.section("world", p.world);
  v.section("limits", p.limits);
  v.list("loads", p.loads);
  v.section("rig", p.rig);
}

}  // namespace tentacle
