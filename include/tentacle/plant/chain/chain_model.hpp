#pragma once
/// \file chain_model.hpp
/// The vertebra-chain plant, compiled: `ChainSpec` + `ChainGeometry` --compile_chain--> `ChainModel`
/// (immutable, shareable), then `make_chain_data()` and `chain_step()` (chain_data.hpp, chain_step.hpp).
///
/// Mechanics (docs/chain_plant.md has the equations):
/// - N = spec.links rigid vertebrae of equal spacing d = l / N. Vertebra i (0-based) spans the arc
///   length [i d, (i+1) d]; joint i sits at s = i d and carries vertebra i (joint 0 joins vertebra 0 to
///   the fixed base, so the base is clamped like the PDE's omega(t, 0) = omega_r, spec §3.2).
/// - Joint coordinates (the generalized coordinates q, "joint angles"), per joint in this order:
///     axis 0: rotation about the parent's -Y axis  (bends the theta channel: +angle = +theta),
///     axis 1: rotation about the parent's +X axis  (3-D only: bends the q channel: +angle = +q),
///     axis 2: rotation about the parent's +Z axis  (3-D, joint_dofs = 3 only: twist).
///   The relative rotation of vertebra i to vertebra i-1 is R_-y(a) R_x(b) R_z(c) (Cardan angles;
///   singular only at |b| = pi/2, far beyond any vertebra joint). 2-D: one hinge per joint (axis 0).
///   Rest (all angles 0) is straight along the base's +Z; with the identity base pose that is the
///   paper's rest omega_r = (pi/2, pi/2) along world +Z.
/// - Each DOF has a linear spring k and damper: spec.joint_springs = continuum: EI / d (twist GJ / d),
///   doubled on the clamp joint (half a spacing from the clamp to the first vertebra centre), so the
///   chain is a second-order discretisation of the elastica; given: spec.joint_stiffness on every
///   bending joint. The dynamics are solved by the articulated-body algorithm, O(N) (chain_step.hpp).
///
/// Frames: "world" is the scenario frame of (2.2); "base" is the frame of the clamp, world_p =
/// base_position + base_rotation * base_p. 2-D models live in the base XZ plane.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/plant/contact_objects.hpp"
#include "tentacle/plant/chain_spec.hpp"
#include "tentacle/plant/loads.hpp"

namespace tentacle {

/// The arm geometry shared with the distributed plant (PlantSpec fields) plus gravity and the base.
struct ChainGeometry {
  double length = 1.0;                        ///< l, m, > 0
  std::vector<double> segments{0.5, 1.0};     ///< segment end points s_1 < ... < s_K = l, m; each a
                                              ///< multiple of l / links (segments are whole vertebrae)
  int dimension = 2;                          ///< 2: planar in the base XZ plane; 3: spatial
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};   ///< world gravitational acceleration, m/s^2 (any direction;
                                              ///< 2-D ignores the component along base Y)
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();  ///< world position of joint 0, m
  Eigen::Matrix3d base_rotation = Eigen::Matrix3d::Identity();  ///< world_R_base, proper rotation;
                                              ///< 2-D: must keep the Y axis (a rotation about Y)
  std::vector<ArmLoad> loads;                 ///< external world-frame forces (plant/loads.hpp): each acts on
                                              ///< the vertebra holding its arc length, at that point of the
                                              ///< vertebra's axis (distributed: per vertebra, the resultant at
                                              ///< the centre of the loaded part); s in [0, l]
  std::vector<ContactObject> objects;         ///< rigid world objects in unilateral Coulomb contact with the
                                              ///< vertebrae (world frame; docs/contact.md); empty: no contact
  ContactSettings contact;                    ///< the contact solver's settings
  std::vector<double> arm_radius;             ///< contact radius of the arm per segment, m (size K, each > 0);
                                              ///< empty: spec.vertebra_radius everywhere
};

/// Every problem of (spec, geometry), each "field = value: rule". Chain fields are named
/// `plant.chain.<field>`, geometry fields `plant.length`, `plant.segments[i]`, `plant.dimension`,
/// `plant.gravity`, `plant.base_pose.rotation`. Never throws.
Diagnostics validate_chain(const ChainSpec& spec, const ChainGeometry& geometry);

/// Compiled chain. Sizes: n_links vertebrae, n_joints = n_links, n_dof = n_links * dofs_per_joint.
struct ChainModel {
  ChainSpec spec;                 ///< as given (validated)
  ChainGeometry geometry;         ///< as given (validated)
  int dimension = 2;              ///< 2 or 3
  int n_links = 0;                ///< N vertebrae (= joints)
  int dofs_per_joint = 1;         ///< 1 (2-D), spec.joint_dofs (3-D)
  int n_dof = 0;                  ///< n_links * dofs_per_joint
  int n_segments = 0;             ///< K
  int n_cables = 0;               ///< 2 (2-D: theta pair) or 4 (3-D: theta pair, q pair); 0 for kTipCouple
  double spacing = 0.0;           ///< d = l / N, m
  double gap = 0.0;               ///< face gap in use, chain_gap(spec, spacing), m
  double vertebra_mass = 0.0;     ///< rho_b d, kg
  Eigen::Vector3d vertebra_inertia = Eigen::Vector3d::Zero();  ///< principal moments about the COM
                                  ///< (x, y, z = axis), solid cylinder of length d - gap, kg m^2
  Eigen::Vector3d gravity_base = Eigen::Vector3d::Zero();      ///< base_rotation^T gravity, m/s^2
  double contact_angle = 0.0;     ///< joint bending angle at which neighbouring faces touch,
                                  ///< 2 atan(gap / (2 vertebra_radius)), rad (reported, not enforced)

  // ---- per DOF (size n_dof) ----
  std::vector<int> dof_joint;     ///< joint (= vertebra) index of each DOF
  std::vector<int> dof_axis;      ///< 0: -Y (theta bend), 1: +X (q bend), 2: +Z (twist)
  Eigen::VectorXd stiffness;      ///< spring k, N m / rad
  Eigen::VectorXd damping;        ///< joint damper, N m s / rad

  // ---- per joint / vertebra (size n_links) ----
  std::vector<int> segment_of;    ///< 0-based segment of vertebra i (and of joint i)
  std::vector<double> s_start;    ///< vertebra arc-length span start i d, m
  std::vector<double> s_end;      ///< vertebra arc-length span end (i+1) d, m

  // ---- per segment (size n_segments) ----
  std::vector<int> first_link;    ///< first vertebra of the segment
  std::vector<int> last_link;     ///< last ("upper") vertebra of the segment
  std::vector<int> film_lower;    ///< vertebra holding the lower end of the segment's film
  std::vector<int> film_upper;    ///< vertebra holding the upper end (= the upper element)
  double film_length = 0.0;       ///< L_s used by every film, m

  // ---- cables (size n_cables): hole position in the vertebra cross-section (body x, y), m ----
  std::vector<Eigen::Vector2d> cable_hole;
  std::vector<int> cable_channel; ///< 0 theta, 1 q
  std::vector<int> cable_side;    ///< +1 pulls for positive channel torque, -1 for negative

  // ---- external loads per vertebra (size n_links; empty without loads), base coordinates ----
  std::vector<Eigen::Vector3d> load_force;   ///< F_i: sum of the forces on vertebra i, N
  std::vector<Eigen::Vector3d> load_lever;   ///< G_i: sum of z_j F_j, z_j the point's height above joint i, N m;
                                             ///< the moment about joint i is e_z x (R_i^T G_i) in body coordinates

  // ---- contact (docs/contact.md; empty without objects) ----
  int n_objects = 0;                          ///< world objects in contact
  std::vector<ContactObject> objects_base;    ///< geometry.objects in base coordinates
  std::vector<double> contact_radius;         ///< capsule radius of vertebra i, m (n_links)
  int contact_rows = 0;                       ///< rows per contact: 2 (2-D: normal, tangent), 3 (3-D)

  // ---- precomputed spatial inertia of each DOF body (only the vertebra's last DOF has mass) ----
  std::vector<Eigen::Matrix3d> inertia_planar;                  ///< 2-D: (omega, x, z) form, else empty
  std::vector<Eigen::Matrix<double, 6, 6>> inertia_spatial;     ///< 3-D: (omega, v) form, else empty
};

/// Compiles a valid (spec, geometry); throws InputError with validate_chain()'s list otherwise.
ChainModel compile_chain(const ChainSpec& spec, const ChainGeometry& geometry);

}  // namespace tentacle
