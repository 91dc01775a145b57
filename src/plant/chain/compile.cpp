// compile_chain: sizes, per-DOF springs and axes, segment and film bookkeeping, spatial inertias.
#include <algorithm>
#include <cmath>

#include "spatial.hpp"
#include "tentacle/plant/chain/chain_model.hpp"

namespace tentacle {

double chain_gap(const ChainSpec& spec, double spacing) { return spec.gap < 0.0 ? kAutoGapFraction * spacing : spec.gap; }

ChainModel compile_chain(const ChainSpec& spec, const ChainGeometry& geometry) {
  Diagnostics d = validate_chain(spec, geometry);
  if (!d.ok()) throw InputError(std::move(d));
  using chain_internal::planar_inertia;
  using chain_internal::spatial_inertia;

  ChainModel m;
  m.spec = spec;
  m.geometry = geometry;
  m.dimension = geometry.dimension;
  m.n_links = spec.links;
  m.dofs_per_joint = m.dimension == 2 ? 1 : spec.joint_dofs;
  m.n_dof = m.n_links * m.dofs_per_joint;
  m.n_segments = static_cast<int>(geometry.segments.size());
  m.spacing = geometry.length / spec.links;
  m.gravity_base = geometry.base_rotation.transpose() * geometry.gravity;
  m.gap = chain_gap(spec, m.spacing);
  m.contact_angle = 2.0 * std::atan(m.gap / (2.0 * spec.vertebra_radius));

  // Vertebra: solid cylinder of length d - gap, mass rho_b d, COM at mid-spacing.
  const double d_body = m.spacing - m.gap, r = spec.vertebra_radius;
  m.vertebra_mass = spec.linear_density * m.spacing;
  const double jt = m.vertebra_mass * (3.0 * r * r + d_body * d_body) / 12.0;
  m.vertebra_inertia = Eigen::Vector3d(jt, jt, 0.5 * m.vertebra_mass * r * r);

  // Joint springs (chain_spec.hpp, ChainJointSprings): continuum doubles the clamp joint (half a
  // spacing from the clamp to the first vertebra centre), given keeps the rig's springs.
  const bool continuum = spec.joint_springs == ChainJointSprings::kContinuum;
  const double k_bend = continuum ? spec.EI / m.spacing : spec.joint_stiffness;
  const double k_twist = spec.GJ / m.spacing;
  m.dof_joint.resize(m.n_dof);
  m.dof_axis.resize(m.n_dof);
  m.stiffness.resize(m.n_dof);
  m.damping.resize(m.n_dof);
  for (int k = 0; k < m.n_dof; ++k) {
    m.dof_joint[k] = k / m.dofs_per_joint;
    m.dof_axis[k] = k % m.dofs_per_joint;
    m.stiffness(k) = (m.dof_axis[k] == 2 ? k_twist : k_bend) * (continuum && m.dof_joint[k] == 0 ? 2.0 : 1.0);
    m.damping(k) = spec.joint_damping;
  }

  // Spatial inertias: only the last DOF frame of a joint is the vertebra body.
  const Eigen::Vector3d com(0, 0, 0.5 * m.spacing), tip(0, 0, m.spacing);
  if (m.dimension == 2) {
    m.inertia_planar.assign(m.n_dof, Eigen::Matrix3d::Zero());
    for (int k = 0; k < m.n_dof; ++k) {
      m.inertia_planar[k] = planar_inertia(m.vertebra_mass, 0.0, com.z(), m.vertebra_inertia.y());
      if (k == m.n_dof - 1) m.inertia_planar[k] += planar_inertia(spec.tip_mass, 0.0, tip.z(), 0.0);
    }
  } else {
    m.inertia_spatial.assign(m.n_dof, Eigen::Matrix<double, 6, 6>::Zero());
    for (int k = m.dofs_per_joint - 1; k < m.n_dof; k += m.dofs_per_joint)
      m.inertia_spatial[k] = spatial_inertia(m.vertebra_mass, com, m.vertebra_inertia);
    m.inertia_spatial[m.n_dof - 1] += spatial_inertia(spec.tip_mass, tip, Eigen::Vector3d::Zero());
  }

  // Segments: vertebra i belongs to the segment containing its midpoint.
  m.segment_of.resize(m.n_links);
  m.s_start.resize(m.n_links);
  m.s_end.resize(m.n_links);
  m.first_link.assign(m.n_segments, -1);
  m.last_link.assign(m.n_segments, -1);
  for (int i = 0; i < m.n_links; ++i) {
    m.s_start[i] = i * m.spacing;
    m.s_end[i] = (i + 1) * m.spacing;
    const double mid = (i + 0.5) * m.spacing;
    int seg = 0;
    while (seg < m.n_segments - 1 && mid > geometry.segments[seg]) ++seg;
    m.segment_of[i] = seg;
    if (m.first_link[seg] < 0) m.first_link[seg] = i;
    m.last_link[seg] = i;
  }

  // Films: upper end at the middle of the segment's last vertebra, lower end L_s below.
  m.film_length = spec.film.length > 0.0 ? spec.film.length : m.spacing;
  m.film_lower.resize(m.n_segments);
  m.film_upper.resize(m.n_segments);
  for (int k = 0; k < m.n_segments; ++k) {
    m.film_upper[k] = m.last_link[k];
    const double a = m.s_end[m.last_link[k]] - 0.5 * m.spacing - m.film_length;
    m.film_lower[k] = std::max(0, static_cast<int>(std::floor(a / m.spacing + 1e-9)));
  }

  // Loads: per vertebra, the force sum F_i and its first moment G_i = sum z F along the vertebra axis.
  if (!geometry.loads.empty()) {
    m.load_force.assign(m.n_links, Eigen::Vector3d::Zero());
    m.load_lever.assign(m.n_links, Eigen::Vector3d::Zero());
    const Eigen::Matrix3d rt = geometry.base_rotation.transpose();
    const auto vertebra_at = [&](double s) { return std::clamp(static_cast<int>(std::floor(s / m.spacing)), 0, m.n_links - 1); };
    for (const ArmLoad& a : geometry.loads) {
      const Eigen::Vector3d f = rt * a.force;
      if (!a.distributed) {
        const int i = vertebra_at(a.s_begin);
        m.load_force[i] += f;
        m.load_lever[i] += (a.s_begin - m.s_start[i]) * f;
        continue;
      }
      for (int i = vertebra_at(a.s_begin); i <= vertebra_at(a.s_end); ++i) {
        const double lo = std::max(a.s_begin, m.s_start[i]), hi = std::min(a.s_end, m.s_end[i]);
        if (!(hi > lo)) continue;
        m.load_force[i] += (hi - lo) * f;
        m.load_lever[i] += (hi - lo) * (0.5 * (lo + hi) - m.s_start[i]) * f;
      }
    }
  }

  // Contact: objects in base coordinates, the capsule radius of each vertebra (its segment's arm radius).
  m.n_objects = static_cast<int>(geometry.objects.size());
  m.contact_rows = m.dimension == 2 ? 2 : 3;
  m.contact_radius.assign(m.n_links, spec.vertebra_radius);
  if (!geometry.arm_radius.empty())
    for (int i = 0; i < m.n_links; ++i) m.contact_radius[i] = geometry.arm_radius[m.segment_of[i]];
  for (ContactObject o : geometry.objects) {
    const Eigen::Matrix3d rt = geometry.base_rotation.transpose();
    o.point = rt * (o.point - geometry.base_position);
    o.direction = (rt * o.direction).normalized();
    m.objects_base.push_back(o);
  }

  // Cables: theta pair on the base -X / +X sides, q pair (3-D) on the -Y / +Y sides.
  if (spec.actuator != ChainActuator::kTipCouple) {
    const double rc = spec.tendon.cable_radius;
    m.cable_hole = {Eigen::Vector2d(-rc, 0), Eigen::Vector2d(rc, 0)};
    m.cable_channel = {0, 0};
    m.cable_side = {+1, -1};
    if (m.dimension == 3) {
      m.cable_hole.push_back(Eigen::Vector2d(0, -rc));
      m.cable_hole.push_back(Eigen::Vector2d(0, rc));
      m.cable_channel.insert(m.cable_channel.end(), {1, 1});
      m.cable_side.insert(m.cable_side.end(), {+1, -1});
    }
    m.n_cables = static_cast<int>(m.cable_hole.size());
  }
  return m;
}

}  // namespace tentacle
