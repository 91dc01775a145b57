// chain_step: theta-method substeps solved by fixed-point iterations of the hybrid ABA
// (the scheme and its reasons are in chain_step.hpp).
#include "tentacle/plant/chain/chain_step.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "contact.hpp"
#include "forces.hpp"
#include "internal.hpp"

namespace tentacle {
namespace ci = chain_internal;

namespace {

double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

// stick <-> slip switches of one DOF in one substep after which it is held at the static bound
constexpr std::uint8_t kBoundaryFlips = 4;

// Pressure lag and motor current lag over h (exact exponentials), then friction limits per DOF.
void advance_slow_states(const ChainModel& m, ChainData& d, double h, const ChainInput& u) {
  const auto& pn = m.spec.pneumatic;
  const double ap = -std::expm1(-h / pn.time_constant);
  for (int k = 0; k < m.n_segments; ++k) {
    const double cmd = std::clamp(u.pressure[k], 0.0, pn.max_pressure);
    d.pressure[k] += (cmd - d.pressure[k]) * ap;
  }
  auto& w = d.work;
  for (int k = 0; k < m.n_dof; ++k) {
    const double p = d.pressure[m.segment_of[m.dof_joint[k]]];
    const double normal = std::max(0.0, p * pn.piston_area - pn.spring_preload);
    w.friction_static(k) = pn.mu_static * normal * pn.friction_radius;
    w.friction_kinetic(k) = pn.mu_kinetic * normal * pn.friction_radius;
  }
  if (m.spec.actuator == ChainActuator::kTendonMotor) {
    const double te = m.spec.motor.electrical_time_constant;
    const double ai = te > 0.0 ? -std::expm1(-h / te) : 1.0;
    for (int ch = 0; ch < 2; ++ch) d.current[ch] += (ci::current_command(m, u.torque[ch]) - d.current[ch]) * ai;
  }
}

// Generalized forces at the theta point (w.q_th, w.v_th), except the rigid-body terms. For the
// motor driver also the rank-2 slope of the friction-through-cable force, d(tau)/d(v) =
// -beta_c g_c j_c^T per channel c (j_c: the "+" cable's length gradient, g_c = dT+/ddT j+ +
// dT-/ddT j-, beta_c = F'(w) / r_p^2), which the iteration treats implicitly (Woodbury).
void joint_forces(const ChainModel& m, ChainData& d, const ChainInput& u, double th_h) {
  auto& w = d.work;
  w.tau = -(m.stiffness.array() * w.q_th.array() + m.damping.array() * w.v_th.array()).matrix();
  w.tau.array() += w.armature.array() * w.x.array();  // modified-Newton correction (exact at the fixed point)
  for (int k = 0; k < m.n_dof; ++k)
    if (w.mode[k] == 0)
      w.tau(k) += w.sign(k) * (w.flips[k] >= kBoundaryFlips ? w.friction_static(k) : w.friction_kinetic(k));
  w.motor_beta = {0.0, 0.0};
  if (m.n_cables == 0) return;
  ci::cable_jacobian(m, w.q_th, w.cable_jacobian);
  const auto& mo = m.spec.motor;
  std::array<double, 2> speed{0.0, 0.0};
  for (int c = 0; c < m.n_cables; ++c)
    if (m.cable_side[c] > 0) speed[m.cable_channel[c]] = -w.cable_jacobian.col(c).dot(w.v_th) / mo.pulley_radius;
  const std::array<double, 2> dT = ci::tension_difference(m, u.torque, d.current, speed);
  ci::cable_tensions(m, dT, d.cable_tension);
  for (int c = 0; c < m.n_cables; ++c) w.tau.noalias() -= d.cable_tension[c] * w.cable_jacobian.col(c);
  d.applied_torque = {dT[0] * m.spec.tendon.cable_radius, dT[1] * m.spec.tendon.cable_radius};
  if (m.spec.actuator != ChainActuator::kTendonMotor) return;
  const double t0 = m.spec.tendon.pretension;
  for (int ch = 0; ch < m.n_cables / 2; ++ch) {
    const double slope = (std::abs(speed[ch]) < mo.friction_velocity ? mo.coulomb_friction / mo.friction_velocity : 0.0) +
                         mo.viscous_friction;
    w.motor_beta[ch] = slope / (mo.pulley_radius * mo.pulley_radius);
    // dT+/d(dT) of cable_tensions: both taut 1/2, minus slack 1, plus slack 0 (dT- = dT+ - 1).
    const double x = dT[ch], dp = (t0 + 0.5 * x >= std::max(0.0, x)) ? 0.5 : (x > 0.0 ? 1.0 : 0.0);
    w.motor_j.col(ch) = w.cable_jacobian.col(2 * ch);
    w.motor_g.col(ch) = dp * w.cable_jacobian.col(2 * ch) + (dp - 1.0) * w.cable_jacobian.col(2 * ch + 1);
    w.tau.noalias() += (th_h * w.motor_beta[ch] * w.motor_j.col(ch).dot(w.x)) * w.motor_g.col(ch);
  }
}

// Woodbury correction of the ABA solution for the implicit motor-friction slope:
// x = y - Z c, (I + th_h B J^T Z) c = th_h B J^T y, lambda = lambda_y - Lambda_Z c.
template <class S>
void motor_correction(const ChainModel& m, ChainData::Work& w, double th_h) {
  const int nc = m.n_cables / 2;
  if (m.spec.actuator != ChainActuator::kTendonMotor || (w.motor_beta[0] == 0.0 && w.motor_beta[1] == 0.0)) return;
  for (int ch = 0; ch < nc; ++ch) ci::aba_resolve<S>(m, w, w.motor_g.col(ch), w.mode, w.motor_z.col(ch), w.motor_lz.col(ch));
  Eigen::Matrix2d a = Eigen::Matrix2d::Identity();
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (int i = 0; i < nc; ++i) {
    b(i) = th_h * w.motor_beta[i] * w.motor_j.col(i).dot(w.x);
    for (int j = 0; j < nc; ++j) a(i, j) += th_h * w.motor_beta[i] * w.motor_j.col(i).dot(w.motor_z.col(j));
  }
  const Eigen::Vector2d c = nc == 1 ? Eigen::Vector2d(b(0) / a(0, 0), 0.0) : Eigen::Vector2d(a.partialPivLu().solve(b));
  for (int ch = 0; ch < nc; ++ch) {
    w.x.noalias() -= c(ch) * w.motor_z.col(ch);
    w.lambda.noalias() -= c(ch) * w.motor_lz.col(ch);
  }
}

// One substep of size h; false if the fixed point (or the friction active set) did not settle.
template <class S>
bool try_substep(const ChainModel& m, ChainData& d, double h, const ChainInput& u) {
  auto& w = d.work;
  const auto& it = m.spec.integrator;
  const double th = it.theta;
  w.armature = (th * h) * m.damping + (th * th * h * h) * m.stiffness;
  // Friction modes at the start: stuck stays stuck, a joint at rest starts stuck, a moving one slips.
  for (int k = 0; k < m.n_dof; ++k) {
    w.sign(k) = 0.0;
    w.mode[k] = 0;
    if (!(w.friction_static(k) > 0.0)) continue;
    if (d.stick[k] || w.v0(k) == 0.0) w.mode[k] = 1;
    else w.sign(k) = -sgn(w.v0(k));
  }
  for (int k = 0; k < m.n_dof; ++k) w.dv(k) = w.mode[k] ? -w.v0(k) : h * w.warm(k);
  std::fill(w.flips.begin(), w.flips.end(), 0);
  const double vscale = 1.0 + w.v0.cwiseAbs().maxCoeff();
  int switches = 0;
  const int max_switches = 4 * m.n_dof + 8;
  for (int iter = 1; iter <= it.max_iterations; ++iter) {
    ++d.stats.iterations;
    w.v_th = w.v0 + th * w.dv;
    w.q_th = w.q0 + (th * h) * w.v_th;
    w.x = w.dv / h;
    ci::aba_kinematics<S>(m, w, w.q_th, w.v_th);
    w.tip_couple = m.spec.actuator == ChainActuator::kTipCouple ? ci::tip_couple_base(m, w, u.torque) : Eigen::Vector3d::Zero();
    w.tip_force = u.tip_force;
    if (m.spec.actuator == ChainActuator::kTipCouple) d.applied_torque = u.torque;
    ci::aba_external<S>(m, w);
    joint_forces(m, d, u, th * h);
    ci::contact_add_forces(m, w, h);
    for (int k = 0; k < m.n_dof; ++k)
      if (w.mode[k]) w.x(k) = -w.v0(k) / h;
    ci::aba_solve<S>(m, w, w.tau, w.armature, w.mode, w.x, w.lambda);
    motor_correction<S>(m, w, th * h);
    if (w.n_contacts > 0) {  // contact impulses on the end-of-substep velocities (contact.hpp)
      if (!w.delassus_ready) ci::contact_delassus<S>(m, w);
      ci::contact_solve(m, d, h);
    }
    w.dv_new = h * w.x;
    if (!w.dv_new.allFinite()) return false;
    // Active set of stick/slip (velocity-level Coulomb friction with a static bound).
    bool changed = false;
    for (int k = 0; k < m.n_dof; ++k) {
      if (!(w.friction_static(k) > 0.0)) continue;
      if (w.flips[k] >= kBoundaryFlips) continue;  // held at the static bound for the rest of the substep
      if (w.mode[k] == 1 && std::abs(w.lambda(k)) > w.friction_static(k)) {
        w.mode[k] = 0, w.sign(k) = sgn(w.lambda(k)), changed = true, ++w.flips[k];
      } else if (w.mode[k] == 0 && (w.v0(k) + w.dv_new(k)) * w.sign(k) >= 0.0) {
        w.mode[k] = 1, w.dv_new(k) = -w.v0(k), changed = true, ++w.flips[k];
        // a DOF that keeps switching sits at the stick/slip boundary (the force to hold it just above mu_s N, the
        // kinetic friction too weak to keep it sliding): it slips against the static bound, which holds it at
        // about zero speed, instead of cycling the active set until the substep fails
        if (w.flips[k] >= kBoundaryFlips) w.mode[k] = 0, w.dv_new(k) = 0.0;
      }
    }
    if (changed) w.delassus_ready = false;  // the stuck DOFs changed: W is rebuilt on the new modes
    if (changed && ++switches > max_switches) return false;
    const double err = (w.dv_new - w.dv).cwiseAbs().maxCoeff();
    w.dv = w.dv_new;
    // with contacts, the fixed point is as exact as the contact solve (world.contact.tolerance, contact_objects.hpp)
    const double accept = std::max(it.tolerance * vscale, w.n_contacts > 0 ? m.geometry.contact.tolerance : 0.0);
    if (!changed && err <= accept) {
      d.stats.mode_switches += switches;
      return true;
    }
  }
  return false;
}

template <class S>
bool substep(const ChainModel& m, ChainData& d, double h, const ChainInput& u, int depth) {
  auto& w = d.work;
  w.q0 = d.q, w.v0 = d.v;
  w.pressure0 = d.pressure;
  w.current0 = d.current;
  w.stick0 = d.stick;
  advance_slow_states(m, d, h, u);
  ++d.stats.substeps;
  if (m.n_objects > 0) {  // contact candidates at the start configuration
    ci::aba_kinematics<S>(m, w, w.q0, w.v0);
    ci::contact_prepare(m, d, h);
  }
  if (try_substep<S>(m, d, h, u)) {
    ci::contact_accept(m, d, h);
    d.v = w.v0 + w.dv;
    d.q = w.q0 + h * (w.v0 + m.spec.integrator.theta * w.dv);
    for (int k = 0; k < m.n_dof; ++k) {
      d.stick[k] = w.mode[k];
      if (!w.mode[k]) w.warm(k) = w.dv(k) / h;
    }
    d.time += h;
    return true;
  }
  // Restore and retry as two half steps.
  d.q = w.q0, d.v = w.v0;
  d.pressure = w.pressure0;
  d.current = w.current0;
  d.stick = w.stick0;
  w.warm.setZero();
  std::fill(w.pair_force.begin(), w.pair_force.end(), Eigen::Vector3d::Zero());
  if (depth >= m.spec.integrator.max_halvings) return false;
  ++d.stats.halvings;
  return substep<S>(m, d, 0.5 * h, u, depth + 1) && substep<S>(m, d, 0.5 * h, u, depth + 1);
}

}  // namespace

ChainStatus chain_step(const ChainModel& m, ChainData& d, double dt, const ChainInput& u) {
  if (!(dt > 0.0)) throw std::invalid_argument("chain_step: dt must be > 0, got " + std::to_string(dt));
  if (static_cast<int>(u.pressure.size()) != m.n_segments)
    throw std::invalid_argument("chain_step: expected " + std::to_string(m.n_segments) + " segment pressures, got " +
                                std::to_string(u.pressure.size()));
  d.stats = ChainStepStats{};
  bool finite = std::isfinite(u.torque[0]) && std::isfinite(u.torque[1]) && d.q.allFinite() && d.v.allFinite();
  for (double p : u.pressure) finite = finite && std::isfinite(p);
  if (!finite) return ChainStatus::kNonFinite;
  const int n = std::max(1, static_cast<int>(std::ceil(dt / m.spec.integrator.max_substep - 1e-9)));
  const double h = dt / n;
  bool ok = true;
  ci::with_space(m, [&](auto s) {
    for (int i = 0; i < n && ok; ++i) ok = substep<decltype(s)>(m, d, h, u, 0);
  });
  ci::update_outputs(m, d, true);
  d.stats.stick_dofs = static_cast<int>(std::count(d.stick.begin(), d.stick.end(), 1));
  return ok ? ChainStatus::kOk : ChainStatus::kNotConverged;
}

}  // namespace tentacle
