#pragma once
// Joint-space forces of the chain that are not rigid-body terms: cable routing and the motor driver.
#include <Eigen/Core>
#include <array>
#include <vector>

#include "tentacle/plant/chain/chain_model.hpp"

namespace tentacle::chain_internal {

/// J(k, c) = d(length of cable c) / d(q_k) at q (n_dof x n_cables). Cable c runs straight across
/// each joint gap from its hole in the lower vertebra (hole, -gap/2) to the hole in the upper one
/// R_rel (hole, +gap/2) (joint-centred parent coordinates); only joint j's angles move that piece.
void cable_jacobian(const ChainModel& m, const Eigen::VectorXd& q, Eigen::MatrixXd& jac);

/// Cable tensions (n_cables, >= 0) for channel tension differences dT (N): with pretension T0,
///   T+ = max(0, dT, T0 + dT / 2),  T- = T+ - dT   (the slack cable carries 0, the other all of dT).
void cable_tensions(const ChainModel& m, const std::array<double, 2>& dT, std::vector<double>& tension);

/// Tension difference per channel from the commanded torque: ideal driver dT = tau / r; the motor
/// driver from the current i and the pulley speed (rad/s, winding the "+" cable positive):
///   dT = (G k_t i - T_c sat(w / w_f) - b_m w) / r_p.
std::array<double, 2> tension_difference(const ChainModel& m, const std::array<double, 2>& tau_cmd,
                                         const std::array<double, 2>& current,
                                         const std::array<double, 2>& pulley_speed);

/// The current command of the motor driver for a torque command: tau / r * r_p / (G k_t), clamped
/// to the current limit.
double current_command(const ChainModel& m, double tau_cmd);

}  // namespace tentacle::chain_internal
