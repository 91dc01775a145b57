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
///   v.list(key, items)   a list of structs (only `phases`, a std::vector<PhaseSpec>).
/// Plain C++, no YAML, so validate() (scenario layer) can use it as well.

#include <concepts>
#include <type_traits>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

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

template <class V, SpecOf<ChainSpec> S>
void describe(V& v, S& p) {
  v.value("links", p.links);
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

template <class V, SpecOf<SensorsSpec> S>
void describe(V& v, S& p) {
  v.section("angle_network", p.angle_network);
  v.section("tip_curvature", p.tip_curvature);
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
  v.section("torque", p.torque);
  v.section("controller", p.controller);
}

template <class V, SpecOf<OutputSpec> S>
void describe(V& v, S& p) {
  v.value("sample_every", p.sample_every);
  v.value("snapshots", p.snapshots);
  v.value("snapshot_every", p.snapshot_every);
  v.value("cylinder_radius", p.cylinder_radius);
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
}

}  // namespace tentacle
