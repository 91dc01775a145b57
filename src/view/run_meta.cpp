#include "tentacle/view/run_meta.hpp"

#include <nlohmann/json.hpp>

#include "tentacle/scenario/enum_names.hpp"

namespace tentacle::view {

namespace {
using nlohmann::json;

json target_json(const ControllerSpec& c) {
  json t = {{"controller", std::string(enum_name(c.kind))}};
  if (c.kind == ControllerKind::kTheorem1) {
    const TargetShapeSpec& s = c.target;
    t["kind"] = std::string(enum_name(s.kind));
    t["desired"] = std::string(enum_name(c.desired));
    t["kappa"] = {s.kappa[0], s.kappa[1]};
    t["relative"] = s.relative;
    t["theta"] = s.theta;
    t["q"] = s.q;
    t["s"] = s.s;
  } else if (c.kind == ControllerKind::kTheorem2) {
    t["kind"] = "tip_curvature";
    t["kappa_tip"] = {c.kappa_tip[0], c.kappa_tip[1]};
    t["film_segment"] = c.film_segment;
  }
  return t;
}
}  // namespace

std::string run_meta_json(const ScenarioSpec& spec, const RunFacts& facts) {
  const PlantSpec& p = spec.plant;
  const bool chain = p.kind == PlantKind::kChain;
  json m;
  m["name"] = spec.name;
  m["plant"] = std::string(enum_name(p.kind));
  m["dimension"] = p.dimension;
  m["length"] = p.length;
  m["radius"] = chain ? p.chain.vertebra_radius : p.length / 60.0;
  m["segments"] = p.segments;
  m["vertebrae"] = chain ? p.chain.links : p.vertebrae;
  json phases = json::array();
  double t = 0.0;
  for (const PhaseSpec& ph : spec.phases) {
    phases.push_back({{"name", ph.name}, {"t_start", t}, {"t_end", t + ph.duration}, {"locked", ph.locked},
                      {"controller", std::string(enum_name(ph.controller.kind))},
                      {"target", target_json(ph.controller)}});
    t += ph.duration;
  }
  m["phases"] = phases;
  m["t_end"] = facts.t_end;
  m["duration"] = t;
  m["status"] = facts.status;
  m["message"] = facts.message;
  m["dt"] = spec.integrator.dt;
  m["snapshot_every"] = spec.output.snapshot_every;
  const AngleNetworkSpec& net = spec.sensors.angle_network;
  m["sensors"] = {{"positions", net.enabled ? net.positions : std::vector<double>{}},
                  {"width", net.width},
                  {"tip_length", spec.sensors.tip_curvature.enabled
                                     ? (spec.sensors.tip_curvature.length > 0.0 ? spec.sensors.tip_curvature.length
                                                                                 : p.length / p.vertebrae)
                                     : 0.0}};
  json films = json::array();
  if (chain) {
    // the film of segment k: from the middle of the segment's last vertebra, L_s down the backbone
    const double d = p.length / p.chain.links;
    const double ls = p.chain.film.length > 0.0 ? p.chain.film.length : d;
    for (std::size_t k = 0; k < p.segments.size(); ++k) {
      const double s1 = p.segments[k] - d / 2.0;
      films.push_back({{"segment", k + 1}, {"s0", std::max(0.0, s1 - ls)}, {"s1", s1}});
    }
  }
  m["films"] = films;
  json objects = json::array();
  for (std::size_t i = 0; i < spec.world.objects.size(); ++i) {
    const WorldObjectSpec& o = spec.world.objects[i];
    const char* kind = o.kind == WorldObjectSpec::Kind::kPlane    ? "plane"
                       : o.kind == WorldObjectSpec::Kind::kSphere ? "sphere"
                                                                  : "cylinder";
    // the name of its output columns (contact_<name>_force, ...; src/sim/monitor.cpp): object<i> when unnamed
    objects.push_back({{"kind", kind}, {"name", o.name.empty() ? "object" + std::to_string(i) : o.name},
                       {"point", o.point}, {"normal", o.normal}, {"axis", o.axis}, {"radius", o.radius},
                       {"length", o.length}, {"contact", o.contact}, {"friction", o.friction}});
  }
  m["world"] = {{"cylinder", spec.world.cylinder.radius > 0.0 ? json{{"radius", spec.world.cylinder.radius}}
                                                               : json(nullptr)},
                {"objects", objects},
                {"arm_radius", spec.world.contact.arm_radius}};
  m["base_pose"] = {{"position", p.base_pose.position}, {"rotation", p.base_pose.rotation}};
  // the frame of the angles in the frames: the base frame on both plants (docs/loads.md#frames,
  // plant/chain/chain_data.hpp); a client turns what it orients by them by base_pose.rotation
  m["angles_frame"] = "base";
  m["tendons"] = chain && p.chain.actuator != ChainActuator::kTipCouple;
  m["pressures"] = chain;
  m["target"] = spec.phases.empty() ? json(nullptr) : target_json(spec.phases.front().controller);
  m["series"] = facts.series;
  m["frames"] = {{"count", facts.frames}, {"points", facts.points}};
  return m.dump();
}

}  // namespace tentacle::view
