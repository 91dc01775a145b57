#pragma once
/// \file controller_design.hpp
/// What a controller needs to know before it runs: the desired state and desired torque, computed from a
/// design model of the arm (here the distributed model (3.1)-(3.3) of the scenario) at the start of a phase.
///
/// Theorem 1 (spec §6.1). The paper asks for a desired state omega^d that satisfies (3.1), (3.3) statically;
/// the literal targets (constant curvature) do not. Modes:
///  - kWsvEquilibrium (default): omega^d(.; tau_d) is the static solution of the design model with tip torque
///    tau_d, and tau_d is the torque for which its weighted state equals that of the literal target,
///    omega~(omega^d) = omega~(omega^lit) (secant iteration; exact in one step without gravity).
///  - kLiteral: omega^d = omega^lit, tau_d = EI kappa^lit(l) (leaves a residual error).
///  - kTipEquilibrium: tau_d = EI kappa^lit(l), omega^d the static solution under it.
/// Theorem 2 (spec §5.2, §6.2): tau_d = EI kappa_d(l) (kPde, the distributed plant's equilibrium, BC (3.46)),
/// or kReduced, (A3.1): tau_d = -l (sigma_C l^2 c kappa'_d / 2 + h_d) with kappa'_d = kappa_d(l) / l.
///
/// The design reads the state at the phase start only where a lock fixes it: the clamped angle omega(s_a)
/// of a locked proximal segment (known to the rig when it locks) and, for a relative target, the same angle.

#include <array>
#include <string>

#include "tentacle/control/theorem1_controller.hpp"
#include "tentacle/control/theorem2_controller.hpp"
#include "tentacle/plant/distributed_plant.hpp"
#include "tentacle/sensing/angle_network.hpp"

namespace tentacle {

struct Theorem1Design {
  bool ok = false;
  std::string message;                        ///< why the design failed
  Theorem1Gains gains;
  std::array<Eigen::VectorXd, 2> omega_d;     ///< desired state at the nodes, rad
  std::array<Eigen::VectorXd, 2> omega_lit;   ///< literal target at the nodes, rad
  Channels wsv_lit{0.0, 0.0};                 ///< omega~(omega^lit), rad
  Channels kappa_lit_tip{0.0, 0.0};           ///< kappa^lit(l), rad/m
  Channels kappa_target{0.0, 0.0};            ///< mean target curvature over the active part, for eta (3.39)
};

/// The literal target omega^lit of `target` at the nodes; relative targets start from w_now(s_a).
std::array<Eigen::VectorXd, 2> literal_target(const DistributedModel& m, int layout, const TargetShapeSpec& target,
                                              const std::array<Eigen::VectorXd, 2>& w_now);

Theorem1Design design_theorem1(const DistributedModel& m, int layout, const AngleNetworkModel& net,
                               const ControllerSpec& c, const std::array<Eigen::VectorXd, 2>& w_now);

struct Theorem2Design {
  bool ok = false;
  std::string message;
  Theorem2Gains gains;
  double active_length = 0.0;  ///< l - s_a, m
};

/// `reading` (n_nodes, or null) is the sensor the law reads as a functional of the design model's nodes,
/// kappa_m = reading . omega; needed by TauDesired::kEquilibrium (theta channel; q uses EI kappa_d).
Theorem2Design design_theorem2(const DistributedModel& m, int layout, const ControllerSpec& c,
                               const std::array<Eigen::VectorXd, 2>& w_now, const Eigen::VectorXd* reading = nullptr);

}  // namespace tentacle
