#pragma once
/// \file chain_step.hpp
/// Time stepping of the vertebra chain, and the lower-level pieces (forward dynamics, energy, state
/// setting) that tests and the integration layer use.
///
/// Equations of motion, per DOF vector q (chain_model.hpp):
///     M(q) q_dd + c(q, q_d) = g(q) - K q - D q_d + tau_tendon(q, T) + tau_friction + J_tip^T C_tip
/// M, c, g: rigid-body inertia, velocity products, gravity of the vertebrae (any direction, any base
/// pose); K, D: diagonal joint springs and dampers; tau_tendon = -sum_c T_c d(L_c)/dq (cables, only
/// T >= 0); tau_friction: pneumatic Coulomb friction with stiction; C_tip: the ideal tip couple.
///
/// Integrator: a theta-method (Moreau-Jean form) on velocities, solved per substep h by fixed-point
/// iterations each of which is ONE O(N) articulated-body pass (Featherstone's ABA, hybrid form):
///     v+ = v + dv,  v_th = v + theta dv,  q+ = q + h v_th,  q_th = q + theta h v_th,
///     M(q_th) dv / h = F(q_th, v_th)      (all forces evaluated at the theta point)
/// theta = 1/2 is the implicit midpoint rule: second order, A-stable, no numerical damping (energy of
/// the linear spring part exactly conserved). Why this scheme: the joint springs are stiff (highest
/// chain frequency ~ 2 sqrt(k / I_vertebra) ~ 3e3 rad/s at N = 24, growing like N), so an explicit
/// scheme needs dt ~ 1e-4..1e-5 s; here K and D are treated implicitly through the "armature"
/// theta h D + theta^2 h^2 K that ABA adds to each joint's articulated inertia, which makes the
/// iteration a modified Newton method whose Jacobian is exact for the stiff (diagonal) part; the
/// motor's regularised Coulomb friction, which reaches every joint through the cable as a steep
/// rank-1 damping per channel, is made implicit too (Woodbury correction with one extra O(N)
/// back-substitution per channel); only gravity, velocity products, cable geometry and d(M)/dq are
/// iterated. It converges in 2-5 passes at
/// h = 1e-3 s, and each pass is O(N). Friction enters at velocity level (stick = prescribed
/// dv_i = -v_i, a hybrid-ABA joint, with the holding torque bounded by mu_s N r_f; slip = kinetic
/// torque opposing the motion; an active-set update inside the same iteration), so a stuck joint
/// has exactly zero velocity: no creep, no chattering. A substep that does not converge is retried
/// as two half steps (spec.integrator.max_halvings times) before kNotConverged is returned.

#include <Eigen/Core>

#include "tentacle/plant/chain/chain_data.hpp"
#include "tentacle/plant/chain/chain_model.hpp"

namespace tentacle {

enum class ChainStatus {
  kOk,            ///< advanced by dt
  kNotConverged,  ///< a substep failed even at the smallest size; data is at the start of that substep
  kNonFinite,     ///< a state or input was not finite; data unchanged from the start of the step
};

/// Advances `data` by dt (s, > 0) under the input `u` held constant. Allocation-free. Throws
/// std::invalid_argument if dt <= 0 or u.pressure.size() != n_segments.
ChainStatus chain_step(const ChainModel& model, ChainData& data, double dt, const ChainInput& u);

/// The motor's current set-point for a boundary torque command (kTendonMotor): i = tau r_p / (r G k_t), clamped to
/// +-motor.current_limit, A; what chain_step's motor model tracks. (tau is N m; r the cable radius.)
double motor_current_command(const ChainModel& model, double tau_cmd) noexcept;
/// The boundary torque a motor current gives through the gearhead, pulley and cables (friction aside), N m:
/// i r G k_t / r_p, the inverse of motor_current_command inside the current limit.
double motor_torque_of_current(const ChainModel& model, double current) noexcept;

/// Sets joint angles and rates (size n_dof each; throws std::invalid_argument otherwise), refreshes
/// the outputs (theta unwrapped along the chain from the base) and resets stick flags.
void chain_set_state(const ChainModel& model, ChainData& data, const Eigen::VectorXd& q,
                     const Eigen::VectorXd& v);

/// Joint angles that give vertebra i the absolute angles (theta[i], q[i]) of (2.2) (base frame,
/// sizes n_links; 2-D reads theta only, q may be empty). Twist angles are 0.
Eigen::VectorXd chain_configuration_from_angles(const ChainModel& model, const std::vector<double>& theta,
                                                const std::vector<double>& q);

/// Energy of the current state, J: kinetic; gravitational -sum_i m_i g . (r_com,i - base_position),
/// plus the potential -sum_j F_j . (r_j - base_position) of the external loads (in `gravity`);
/// elastic 1/2 sum k q^2 (springs). Conserved by the dynamics when damping, friction and actuation
/// are off.
struct ChainEnergy {
  double kinetic = 0.0;
  double gravity = 0.0;
  double elastic = 0.0;
  [[nodiscard]] double total() const { return kinetic + gravity + elastic; }
};
ChainEnergy chain_energy(const ChainModel& model, ChainData& data);

/// Unconstrained forward dynamics by ABA at (q, v) with joint torques tau (all size n_dof): returns
/// q_dd of M(q) q_dd + c(q, v) = g(q) + tau (no springs, dampers, friction or actuators). Uses
/// data's workspace. For tests and the integration layer.
Eigen::VectorXd chain_forward_dynamics(const ChainModel& model, ChainData& data, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& v, const Eigen::VectorXd& tau);

/// Generalized cable forces at q for cable tensions T (size n_cables, negative values are treated as
/// slack = 0): tau_j = -sum_c T_c d(L_c)/d(q_j), with L_c the straight-line length of cable c between
/// its holes. Each joint's term depends on that joint's angles only. Size n_dof.
Eigen::VectorXd chain_tendon_torques(const ChainModel& model, const Eigen::VectorXd& q,
                                     const std::vector<double>& tension);

}  // namespace tentacle
