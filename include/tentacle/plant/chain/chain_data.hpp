#pragma once
/// \file chain_data.hpp
/// Everything that changes while the chain runs: state, the outputs the sensors read, workspace.
/// One `ChainData` per run (make_chain_data); `chain_step()` updates it in place without allocating.
///
/// Outputs are refreshed at the end of every chain_step (and by chain_set_state):
/// - `vertebrae[i]`: arc-length span [s_start, s_end] and the absolute angles of vertebra i in the
///   paper's (2.2) convention, t = (cos th sin q, cos q, sin th sin q) in world coordinates, with
///   their rates. Rest along +Z is theta = q = pi/2. 2-D: q = pi/2, q_dot = 0. theta is continuous
///   (unwrapped): along the chain from the base, and in time from the previous step.
/// - `joint_positions[j]`, j = 0..N: world position of joint j (j = 0 the base, j = N the tip), i.e.
///   the backbone polyline r(s_j) of (2.2) at s_j = j d.
/// - `films[k]`: the thick-film curvature sensor of segment k (thick_film.hpp).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "tentacle/plant/chain/chain_model.hpp"
#include "tentacle/plant/chain/thick_film.hpp"

namespace tentacle {

/// What the controllers and the phase logic command, held over one chain_step.
struct ChainInput {
  std::array<double, 2> torque{0.0, 0.0};  ///< commanded boundary torque tau per channel, N m
                                           ///< ([0] theta, [1] q; 2-D uses [0] only)
  std::vector<double> pressure;            ///< commanded gauge pressure per segment, Pa (size
                                           ///< n_segments; clamped to [0, max_pressure]); 0 = released,
                                           ///< spec.pneumatic.max_pressure = locked
  /// A point force at the tip (s = l, on the last vertebra: the wrench a constant `loads:` point force at the tip
  /// gives, ChainModel::load_force / load_lever), base coordinates, N; zero = none. Set between steps by a live
  /// push (sim/perturbation.hpp set_tip_force); not part of chain_energy's potential (it may change at any time).
  Eigen::Vector3d tip_force = Eigen::Vector3d::Zero();
};

/// An input of the right size, all zero.
ChainInput make_chain_input(const ChainModel& model);

/// One vertebra as the sensors see it.
struct VertebraSample {
  double s_start = 0.0;    ///< m
  double s_end = 0.0;      ///< m
  double theta = 0.0;      ///< rad, (2.2)
  double q = 0.0;          ///< rad, (2.2)
  double theta_dot = 0.0;  ///< rad/s
  double q_dot = 0.0;      ///< rad/s
};

/// Counters of the last chain_step (for diagnostics and benchmarks).
struct ChainStepStats {
  int substeps = 0;        ///< substeps taken (including halved ones)
  int iterations = 0;      ///< fixed-point iterations summed over substeps
  int halvings = 0;        ///< substeps retried at half size
  int stick_dofs = 0;      ///< DOFs in stick at the end of the step
  int mode_switches = 0;   ///< stick <-> slip transitions accepted during the step
  bool singular = false;   ///< some vertebra at the chart singularity sin q ~ 0 (theta undefined)
  int face_contact = 0;    ///< joints bent beyond ChainModel::contact_angle at the end of the step:
                           ///< the real vertebra faces would touch there (contact is not modelled)
  int contacts = 0;        ///< (vertebra, object) pairs with a positive normal force at the end of the step
  int contact_sweeps = 0;  ///< projected Gauss-Seidel sweeps, summed over the step's solves
  int contact_unconverged = 0;  ///< substeps whose accepted contact solve stopped at the sweep cap
  double max_penetration = 0.0; ///< largest penetration -gap (>= 0) at the start of the step's substeps, m
};

/// The contact between vertebra i and object o in the last substep of a step (ChainData::contacts[i * n_objects + o]).
/// Forces are the mean over that substep (impulse / h), on the vertebra, world frame magnitudes.
struct ContactSample {
  double gap = 0.0;          ///< signed gap at the start of the substep, m (< 0: penetration); margin + 1 if far
  double normal = 0.0;       ///< normal force lambda_n >= 0, N (pushes the vertebra away from the object)
  double tangential = 0.0;   ///< |friction force|, N (<= mu lambda_n)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< total contact force on the vertebra, world frame, N
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< contact point on the arm surface, world frame, m
};

struct ChainData {
  // ---- state ----
  double time = 0.0;                 ///< s, advanced by chain_step
  Eigen::VectorXd q;                 ///< joint angles (n_dof), rad, layout of chain_model.hpp
  Eigen::VectorXd v;                 ///< joint rates (n_dof), rad/s
  std::vector<double> pressure;      ///< actual segment pressure (n_segments), Pa
  std::array<double, 2> current{0.0, 0.0};  ///< motor current per channel, A (kTendonMotor)
  std::vector<std::uint8_t> stick;   ///< 1 if the DOF is held by static friction (n_dof)

  // ---- outputs ----
  std::vector<VertebraSample> vertebrae;        ///< (n_links)
  std::vector<Eigen::Vector3d> joint_positions; ///< (n_links + 1), world, m
  std::vector<ThickFilmReading> films;          ///< (n_segments)
  std::vector<double> cable_tension;            ///< (n_cables), N, >= 0 (cables only pull)
  std::array<double, 2> applied_torque{0.0, 0.0}; ///< kTipCouple: the couple applied; tendons: the
                                                ///< tension difference times cable_radius, N m
  std::vector<ContactSample> contacts;          ///< (n_links * n_objects), vertebra-major
  ChainStepStats stats;

  // ---- workspace (sized by make_chain_data; not part of the contract) ----
  struct Work {
    Eigen::VectorXd q0, v0, dv, dv_new, x, q_th, v_th, tau, armature, lambda, friction_static,
        friction_kinetic, sign, warm;
    Eigen::MatrixXd cable_jacobian;       ///< d(cable length)/d(q) (n_dof x n_cables)
    Eigen::MatrixXd motor_j, motor_g, motor_z, motor_lz;  ///< rank-2 motor-friction Jacobian terms (n_dof x 2)
    std::array<double, 2> motor_beta{0.0, 0.0};
    std::vector<std::uint8_t> mode;       ///< per DOF: 0 free, 1 stick
    std::vector<std::uint8_t> stick0;     ///< stick flags at the start of a substep
    std::vector<std::uint8_t> flips;      ///< per DOF: stick <-> slip switches in this substep; >= 3: held at the
                                          ///< static bound (slip with the static friction, no re-stick)
    std::vector<double> pressure0;        ///< pressures at the start of a substep
    std::array<double, 2> current0{0.0, 0.0};
    std::vector<Eigen::Matrix3d> Xp, IAp; ///< planar ABA (n_dof)
    std::vector<Eigen::Vector3d> vp, cp, pAp, ap, Up;
    std::vector<Eigen::Matrix<double, 6, 6>> Xs, IAs;  ///< spatial ABA (n_dof)
    std::vector<Eigen::Matrix<double, 6, 1>> vs, cs, pAs, as, Us;
    std::vector<double> Dinv, u;
    std::vector<Eigen::Matrix3d> R;       ///< base_R_frame of each DOF frame
    std::vector<Eigen::Vector3d> p;       ///< base position of each DOF frame origin
    std::vector<Eigen::Vector3d> omega;   ///< angular velocity of each DOF frame, base coords
    Eigen::Vector3d tip_couple = Eigen::Vector3d::Zero();  ///< base coords
    Eigen::Vector3d tip_force = Eigen::Vector3d::Zero();   ///< ChainInput::tip_force of the step, base coords
    // contact (sized for every (vertebra, object) pair being active; rows = contact_rows per contact)
    int n_contacts = 0;                   ///< candidates of this substep
    bool delassus_ready = false;          ///< W, Z, LZ computed for this substep
    bool pgs_capped = false;              ///< the last solve stopped at the sweep cap
    std::vector<int> c_pair;              ///< pair index i * n_objects + o of each candidate
    std::vector<int> c_body;              ///< DOF frame of the vertebra body of each candidate
    std::vector<double> c_mu, c_bias, c_gap;   ///< friction, normal velocity target, gap per candidate
    std::vector<Eigen::Vector3d> c_dir;   ///< base-frame direction of each row (normal, tangent(s))
    std::vector<Eigen::Vector3d> c_point; ///< base-frame contact point of each candidate
    Eigen::MatrixXd c_J;                  ///< contact Jacobian, transposed: column r = row r of J (n_dof x rows)
    Eigen::MatrixXd c_Z, c_LZ;            ///< (M + A)^-1 J^T and the stuck DOFs' holding torques (n_dof x rows)
    Eigen::MatrixXd c_W;                  ///< Delassus operator J (M + A)^-1 J^T (rows x rows)
    Eigen::VectorXd c_P, c_applied, c_u, c_dP;  ///< impulses (solved, in tau), contact velocities, change (rows)
    std::vector<Eigen::Vector3d> pair_force;  ///< warm start: the last accepted force per pair, base frame, N
  } work;
};

/// A data block for `model`, at rest in the straight configuration (all joint angles 0), pressures
/// and currents 0, outputs filled.
ChainData make_chain_data(const ChainModel& model);

}  // namespace tentacle
