#pragma once
/// \file monitor.hpp
/// The quantities recorded along a run (the columns of timeseries.csv) and the node-wise shape of a
/// snapshot (the rows of shapes.csv), computed from Model and Data without changing them.
///
/// Columns (2-D runs omit the q variants of the sensor and controller columns):
///  t [s], phase (0-based index), tau_theta, tau_q [N m] (applied torque), tip_x, tip_y, tip_z [m] (r(l), (2.2)),
///  kappa_tip_theta, kappa_tip_q [rad/m] (omega_s(l) of the state, second-order one-sided difference),
///  theta_tip, q_tip [rad], energy [J] (discrete energy, plant/distributed_plant.hpp);
///  angle network: wsv_<ch> [rad] and wsv_rate_<ch> [rad/s] (the true weighted state (3.8) of the state),
///  y<i>_<ch> [rad m], yrate<i>_<ch> [rad m/s] (the delivered readings), what<i>_<ch> [rad] (y_i / int chi^i),
///  kappa_hat_<ch> [rad/m] (chord curvature of the estimates, spec §4.1);
///  Theorem 1: wsv_err_<ch> [rad] (omega~^d - omega~), wsv_err_rate_<ch> [rad/s], V (A2.1) with P (A2.4) [N rad^2, per unit length of arm], at the alpha of
///  PhaseModel::lyapunov_alpha (the corrected certificate's alpha* where it holds, else the printed one's);
///  tip sensor: kappa_m_<ch> [rad/m], kappa_m_rate_<ch> (delivered); Theorem 2: kappa_err_<ch> (kappa_d(l) -
///  kappa_m), kappa_err_rate_<ch>; either theorem: eta_<ch> (3.39) [rad^2/m^2] and J_<ch> (A1.2) [1/m], V.
/// Chain runs add: tau_cmd_<ch> (the commanded torque; tau_<ch> is what the actuator delivers), current_<ch> [A],
///  film<k>_kappa, film<k>_kappa_rate (the delivered thick-film reading of segment k+1 and its rate), film<k>_true
///  (the film span's true curvature), film<k>_counts (ADC), pressure<k> [Pa], stick_dofs (joints held by friction);
///  per contact object <o> of world.objects (its name, else object<i>): contact_<o>_force (the grasp force, the sum of
///  the vertebrae's normal forces, N), contact_<o>_length (vertebrae with a positive normal force times the spacing,
///  m), contact_<o>_fn<v> and contact_<o>_ft<v> (vertebra v's normal force and |friction force|, N; docs/contact.md).
/// 3-D runs add: singular (1 when some sample sits at the chart singularity sin q = 0, where theta is undefined and
///  the controllers' angle readings lose meaning: the "singular position" of Theorems 1 and 2; summary.json warns).
/// A column that does not apply in a phase (a Theorem 2 error during a Theorem 1 phase) is absent
/// (`present` false): written as an empty cell.

#include <string>
#include <vector>

#include "tentacle/sim/simulation.hpp"

namespace tentacle {

class Monitor {
 public:
  explicit Monitor(const Model& m);
  [[nodiscard]] const std::vector<std::string>& names() const { return names_; }
  /// Fills one row (names().size() values) and its presence mask. No allocation after construction.
  void evaluate(const Model& m, const Data& d, std::vector<double>& row, std::vector<char>& present);
  /// Node-wise shape: s, theta, q, x, y, z, kappa_theta, kappa_q (n_nodes x 8).
  void shape(const Model& m, const Data& d, Eigen::Matrix<double, Eigen::Dynamic, 8>& out);

 private:
  std::vector<std::string> names_;
  int n_sensors_ = 0, n_channels_ = 1;
  bool network_ = false, tip_ = false, any_t1_ = false, any_t2_ = false, chain_ = false;
  ChainData scratch_chain_;  // energy evaluation of the chain (needs a workspace)
  Eigen::Matrix<double, Eigen::Dynamic, 3> r_;
  Eigen::VectorXd d1_;
  DistributedData scratch_;  // gravity evaluation for the Jacobian entries
};

}  // namespace tentacle
