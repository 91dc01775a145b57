// validate_chain: every problem of (ChainSpec, ChainGeometry) at once, "field = value: rule".
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>

#include "tentacle/plant/chain/chain_model.hpp"

namespace tentacle {
namespace {

struct Checker {
  Diagnostics& d;
  std::string prefix;
  // Comparisons are written so that NaN fails every rule.
  void positive(const char* f, double x) {
    if (!(x > 0.0) || !std::isfinite(x)) d.add(prefix + f, format_number(x), "must be > 0");
  }
  void nonnegative(const char* f, double x) {
    if (!(x >= 0.0) || !std::isfinite(x)) d.add(prefix + f, format_number(x), "must be >= 0");
  }
};

void check_geometry(const ChainGeometry& g, Diagnostics& d) {
  if (!(g.length > 0.0) || !std::isfinite(g.length)) d.add("plant.length", format_number(g.length), "must be > 0");
  if (g.dimension != 2 && g.dimension != 3)
    d.add("plant.dimension", std::to_string(g.dimension), "must be 2 or 3");
  if (g.segments.empty()) d.add("plant.segments", "[]", "must list at least one segment end point");
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    const double s = g.segments[i];
    const double prev = i == 0 ? 0.0 : g.segments[i - 1];
    if (!(s > prev)) d.add("plant.segments[" + std::to_string(i) + "]", format_number(s), "must be > " + format_number(prev) + " (strictly increasing, > 0)");
  }
  if (!g.segments.empty() && std::abs(g.segments.back() - g.length) > 1e-9 * std::max(1.0, g.length))
    d.add("plant.segments[" + std::to_string(g.segments.size() - 1) + "]", format_number(g.segments.back()),
          "the last segment end must equal plant.length = " + format_number(g.length));
  if (!g.gravity.allFinite()) d.add("plant.gravity", "", "must be finite");
  if (!g.base_position.allFinite()) d.add("plant.base_pose.position", "", "must be finite");
  const Eigen::Matrix3d& r = g.base_rotation;
  if (!r.allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-9 || r.determinant() < 0.0)
    d.add("plant.base_pose.rotation", "", "must be a proper rotation matrix (R^T R = I, det R = +1)");
  else if (g.dimension == 2 && (r.col(1) - Eigen::Vector3d::UnitY()).norm() > 1e-9)
    d.add("plant.base_pose.rotation", "", "2-D chains move in the XZ plane: the rotation must keep the Y axis");
}

}  // namespace

Diagnostics validate_chain(const ChainSpec& c, const ChainGeometry& g) {
  Diagnostics d;
  check_geometry(g, d);
  Checker ck{d, "plant.chain."};
  if (c.links < 2) d.add("plant.vertebrae", std::to_string(c.links), "must be >= 2 (the chain's rigid links)");
  if (c.joint_dofs != 2 && c.joint_dofs != 3)
    d.add("plant.chain.joint_dofs", std::to_string(c.joint_dofs), "must be 2 (universal) or 3 (spherical)");
  if (!(c.linear_density > 0.0) || !std::isfinite(c.linear_density))
    d.add("plant.rho_b", format_number(c.linear_density), "must be > 0 (the chain's linear density)");
  ck.positive("vertebra_radius", c.vertebra_radius);
  if (std::isnan(c.gap)) d.add("plant.chain.gap", format_number(c.gap), "must be a number (>= 0, or < 0 for auto)");
  ck.nonnegative("tip_mass", c.tip_mass);
  ck.positive("EI", c.EI);
  if (c.joint_springs == ChainJointSprings::kGiven)
    ck.positive("joint_stiffness", c.joint_stiffness);
  else if (c.joint_stiffness != 0.0)
    d.add("plant.chain.joint_stiffness", format_number(c.joint_stiffness),
          "must be 0 (unset) with plant.chain.joint_springs = continuum (springs from EI); "
          "set plant.chain.joint_springs = given for a rig with given joint springs");
  ck.positive("GJ", c.GJ);
  ck.nonnegative("joint_damping", c.joint_damping);
  ck.nonnegative("drag", c.drag);

  const bool geometry_ok = g.length > 0.0 && std::isfinite(g.length) && c.links >= 2;
  const double spacing = geometry_ok ? g.length / c.links : 0.0;
  if (geometry_ok) {
    if (chain_gap(c, spacing) >= spacing)
      d.add("plant.chain.gap", format_number(c.gap), "must be < the vertebra spacing plant.length / plant.vertebrae = " + format_number(spacing));
    // Segments are whole vertebrae: every end point on a joint.
    for (std::size_t i = 0; i < g.segments.size(); ++i) {
      const double n = g.segments[i] / spacing;
      if (std::abs(n - std::round(n)) > 1e-6)
        d.add("plant.segments[" + std::to_string(i) + "]", format_number(g.segments[i]),
              "must be a multiple of the vertebra spacing " + format_number(spacing) + " (segments hold whole vertebrae)");
    }
  }

  Checker pn{d, "plant.chain.pneumatic."};
  const auto& p = c.pneumatic;
  pn.positive("time_constant", p.time_constant);
  pn.positive("max_pressure", p.max_pressure);
  pn.nonnegative("piston_area", p.piston_area);
  pn.nonnegative("spring_preload", p.spring_preload);
  pn.nonnegative("friction_radius", p.friction_radius);
  pn.nonnegative("mu_kinetic", p.mu_kinetic);
  if (!(p.mu_static >= p.mu_kinetic) || !std::isfinite(p.mu_static))
    d.add("plant.chain.pneumatic.mu_static", format_number(p.mu_static),
          "must be >= plant.chain.pneumatic.mu_kinetic = " + format_number(p.mu_kinetic));

  // Cables exist only with tendons: the ideal tip couple does not check their geometry.
  const bool tendons = c.actuator != ChainActuator::kTipCouple;
  Checker td{d, "plant.chain.tendon."};
  if (tendons) td.positive("cable_radius", c.tendon.cable_radius);
  td.nonnegative("pretension", c.tendon.pretension);
  if (tendons && geometry_ok && !(chain_gap(c, spacing) > 0.0))
    d.add("plant.chain.gap", format_number(c.gap), "must be > 0 with tendons (the cable spans the gap between holes)");
  if (tendons && c.tendon.cable_radius >= c.vertebra_radius && c.vertebra_radius > 0.0)
    d.add("plant.chain.tendon.cable_radius", format_number(c.tendon.cable_radius),
          "must be < plant.chain.vertebra_radius = " + format_number(c.vertebra_radius) + " (holes inside the vertebra)");

  Checker mo{d, "plant.chain.motor."};
  const auto& m = c.motor;
  mo.positive("torque_constant", m.torque_constant);
  mo.positive("gear_ratio", m.gear_ratio);
  mo.positive("pulley_radius", m.pulley_radius);
  mo.positive("current_limit", m.current_limit);
  mo.nonnegative("electrical_time_constant", m.electrical_time_constant);
  mo.nonnegative("coulomb_friction", m.coulomb_friction);
  mo.nonnegative("viscous_friction", m.viscous_friction);
  mo.positive("friction_velocity", m.friction_velocity);

  Checker fi{d, "plant.chain.film."};
  const auto& f = c.film;
  fi.nonnegative("length", f.length);
  fi.positive("r0", f.r0);
  fi.positive("beta", f.beta);
  fi.positive("excitation", f.excitation);
  fi.positive("gain", f.gain);
  fi.positive("adc_range", f.adc_range);
  if (f.adc_bits < 8 || f.adc_bits > 24) d.add("plant.chain.film.adc_bits", std::to_string(f.adc_bits), "must be in [8, 24]");
  if (geometry_ok && f.length > 0.0) {
    double shortest = g.length;
    for (std::size_t i = 0; i < g.segments.size(); ++i)
      shortest = std::min(shortest, g.segments[i] - (i == 0 ? 0.0 : g.segments[i - 1]));
    if (f.length > shortest - 0.5 * spacing + 1e-12)
      d.add("plant.chain.film.length", format_number(f.length),
            "must be <= the shortest segment minus half a vertebra = " + format_number(shortest - 0.5 * spacing));
  }

  for (std::size_t i = 0; i < g.objects.size(); ++i) {
    const ContactObject& o = g.objects[i];
    const std::string at = "world.objects[" + std::to_string(i) + "].";
    if (!o.point.allFinite()) d.add(at + "point", "", "must be finite");
    if (!(o.direction.norm() > 0.0) || !o.direction.allFinite())
      d.add(at + (o.kind == ContactObject::Kind::kPlane ? "normal" : "axis"), "", "must be a finite non-zero vector");
    if (o.kind != ContactObject::Kind::kPlane && !(o.radius > 0.0 && std::isfinite(o.radius)))
      d.add(at + "radius", format_number(o.radius), "must be > 0");
    if (!(o.friction >= 0.0) || !std::isfinite(o.friction)) d.add(at + "friction", format_number(o.friction), "must be >= 0");
    if (!(o.half_length > 0.0)) d.add(at + "length", format_number(2.0 * o.half_length), "must be > 0 (0 in the file: infinite)");
  }
  if (!g.arm_radius.empty() && g.arm_radius.size() != g.segments.size())
    d.add("world.contact.arm_radius", std::to_string(g.arm_radius.size()) + " values",
          "must have one value per segment (" + std::to_string(g.segments.size()) + ") or be empty");
  for (std::size_t k = 0; k < g.arm_radius.size(); ++k)
    if (!(g.arm_radius[k] > 0.0) || !std::isfinite(g.arm_radius[k]))
      d.add("world.contact.arm_radius[" + std::to_string(k) + "]", format_number(g.arm_radius[k]), "must be > 0");
  const ContactSettings& cs = g.contact;
  if (cs.max_iterations < 1) d.add("world.contact.max_iterations", std::to_string(cs.max_iterations), "must be >= 1");
  if (!(cs.tolerance > 0.0)) d.add("world.contact.tolerance", format_number(cs.tolerance), "must be > 0");
  if (!(cs.drift_rate >= 0.0 && cs.drift_rate <= 1.0)) d.add("world.contact.drift_rate", format_number(cs.drift_rate), "must be in [0, 1]");
  if (!(cs.margin >= 0.0) || !std::isfinite(cs.margin)) d.add("world.contact.margin", format_number(cs.margin), "must be >= 0");

  const auto& it = c.integrator;
  if (!(it.theta >= 0.5 && it.theta <= 1.0))
    d.add("plant.chain.integrator.theta", format_number(it.theta), "must be in [0.5, 1]");
  Checker in{d, "plant.chain.integrator."};
  in.positive("max_substep", it.max_substep);
  in.positive("tolerance", it.tolerance);
  if (it.max_iterations < 2)
    d.add("plant.chain.integrator.max_iterations", std::to_string(it.max_iterations), "must be >= 2");
  if (it.max_halvings < 0 || it.max_halvings > 20)
    d.add("plant.chain.integrator.max_halvings", std::to_string(it.max_halvings), "must be in [0, 20]");
  return d;
}

}  // namespace tentacle
