// Cable routing geometry, tensions, and the DC-motor driver.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "forces.hpp"
#include "spatial.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

namespace tentacle::chain_internal {

void cable_jacobian(const ChainModel& m, const Eigen::VectorXd& q, Eigen::MatrixXd& jac) {
  const double g2 = 0.5 * m.gap;
  const int n = m.dofs_per_joint;
  for (int j = 0; j < m.n_links; ++j) {
    // Axes of the joint's DOFs in the parent frame, and the relative rotation.
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    Eigen::Vector3d axis[3];
    for (int i = 0; i < n; ++i) {
      const int k = j * n + i;
      axis[i] = r * axis_vector(m.dof_axis[k]);
      r = r * axis_rotation(m.dof_axis[k], q(k));
    }
    for (int c = 0; c < m.n_cables; ++c) {
      const Eigen::Vector3d lower(m.cable_hole[c].x(), m.cable_hole[c].y(), -g2);
      const Eigen::Vector3d upper = r * Eigen::Vector3d(m.cable_hole[c].x(), m.cable_hole[c].y(), g2);
      const Eigen::Vector3d u = (upper - lower).normalized();
      // Rotating the upper vertebra about axis a moves its hole by a x upper.
      for (int i = 0; i < n; ++i) jac(j * n + i, c) = u.dot(axis[i].cross(upper));
    }
  }
}

void cable_tensions(const ChainModel& m, const std::array<double, 2>& dT, std::vector<double>& tension) {
  const double t0 = m.spec.tendon.pretension;
  for (int c = 0; c < m.n_cables; ++c) {
    const double d = dT[m.cable_channel[c]];
    const double plus = std::max({0.0, d, t0 + 0.5 * d});
    tension[c] = m.cable_side[c] > 0 ? plus : plus - d;
  }
}

double current_command(const ChainModel& m, double tau_cmd) {
  const auto& mo = m.spec.motor;
  const double i = tau_cmd / m.spec.tendon.cable_radius * mo.pulley_radius / (mo.gear_ratio * mo.torque_constant);
  return std::clamp(i, -mo.current_limit, mo.current_limit);
}

}  // namespace tentacle::chain_internal

namespace tentacle {

double motor_current_command(const ChainModel& m, double tau_cmd) noexcept {
  return chain_internal::current_command(m, tau_cmd);
}

double motor_torque_of_current(const ChainModel& m, double current) noexcept {
  const auto& mo = m.spec.motor;
  return current * m.spec.tendon.cable_radius * mo.gear_ratio * mo.torque_constant / mo.pulley_radius;
}

}  // namespace tentacle

namespace tentacle::chain_internal {

std::array<double, 2> tension_difference(const ChainModel& m, const std::array<double, 2>& tau_cmd,
                                         const std::array<double, 2>& current,
                                         const std::array<double, 2>& pulley_speed) {
  std::array<double, 2> dT{0.0, 0.0};
  const auto& mo = m.spec.motor;
  for (int ch = 0; ch < 2; ++ch) {
    if (m.spec.actuator == ChainActuator::kTendonIdeal) {
      dT[ch] = tau_cmd[ch] / m.spec.tendon.cable_radius;
    } else {
      const double w = pulley_speed[ch];
      const double friction = mo.coulomb_friction * std::clamp(w / mo.friction_velocity, -1.0, 1.0) + mo.viscous_friction * w;
      dT[ch] = (mo.gear_ratio * mo.torque_constant * current[ch] - friction) / mo.pulley_radius;
    }
  }
  return dT;
}

}  // namespace tentacle::chain_internal

namespace tentacle {

Eigen::VectorXd chain_tendon_torques(const ChainModel& m, const Eigen::VectorXd& q, const std::vector<double>& tension) {
  if (q.size() != m.n_dof || static_cast<int>(tension.size()) != m.n_cables)
    throw std::invalid_argument("chain_tendon_torques: expected q of size " + std::to_string(m.n_dof) + " and " +
                                std::to_string(m.n_cables) + " tensions, got " + std::to_string(q.size()) + " and " +
                                std::to_string(tension.size()));
  Eigen::MatrixXd jac(m.n_dof, m.n_cables);
  chain_internal::cable_jacobian(m, q, jac);
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.n_dof);
  for (int c = 0; c < m.n_cables; ++c) tau -= std::max(0.0, tension[c]) * jac.col(c);
  return tau;
}

}  // namespace tentacle
