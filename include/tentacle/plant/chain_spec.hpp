#pragma once
/// \file chain_spec.hpp
/// Parameters of the vertebra-chain plant: the physical arm of the paper's Section 6 as a multibody
/// model (a serial chain of rigid vertebrae with spring joints, pneumatic joint friction, antagonistic
/// tendons driven by a DC motor, thick-film curvature sensors). Plain struct, SI units, no Eigen.
///
/// The geometry shared with the distributed plant (length l, segment end points, dimension, gravity,
/// base pose) is NOT here: it is passed to `compile_chain()` as a `ChainGeometry`
/// (`plant/chain/chain_model.hpp`). Every field below is validated by `validate_chain()`, which names
/// it `plant.chain.<field>` (nested: `plant.chain.motor.current_limit`), except `links` and
/// `linear_density`, which a scenario keeps once for both plants as `plant.vertebrae` and `plant.rho_b`.
///
/// Defaults describe a plausible rig for the paper's arm: l = 1 m, 0.8 kg/m, 24 vertebrae in two
/// segments of 12 (spec §8). The paper gives no rig numbers (spec §8 "Experiment"); the reasons for
/// each value are in docs/chain_plant.md. They are chosen so that (i) the arm stands up under its own
/// weight (rho g l^3 / EI = 5.2 < 7.84, the self-weight buckling limit), (ii) the tendons reach the
/// experiment's curvatures 1.4 and -2.25 rad/m (EI kappa + gravity <= ~6.5 N m) inside the motor's
/// current limit (7.5 N m at the tip), and (iii) a locked segment holds the quasi-static moment
/// change of the experiment's Step 2 (EI * 3.65 rad/m = 5.5 N m < 5.66 N m).

#include <vector>

namespace tentacle {

/// How the commanded boundary torque (ChainInput::torque, N m per channel) reaches the arm.
enum class ChainActuator {
  kTipCouple,    ///< ideal couple on the last vertebra, the PDE's EI omega_s(l) = tau (3.3): tau_theta
                 ///< about the tip vertebra's -Y axis, tau_q about its +X axis (= the (2.2) channel axes
                 ///< e_q, -e_theta in 2-D and at rest; no chart singularity)
  kTendonIdeal,  ///< tendons with tension difference tau / cable_radius, no motor (ideal driver)
  kTendonMotor,  ///< tendons driven by the DC motor model below (the rig; default)
};

/// Pneumatic friction brakes (paper §6: one single-acting mini-cylinder per element, one pneumatic
/// circuit per segment). Segment pressure p (gauge, Pa) follows its command with a first-order lag;
/// the piston presses a pad with normal force N = max(0, p * piston_area - spring_preload); every
/// joint of the segment then has static / kinetic friction torque limits mu_s N r_f / mu_k N r_f.
struct ChainPneumaticSpec {
  double time_constant = 0.05;   ///< tau_p of dp/dt = (p_cmd - p) / tau_p, s, > 0
  double max_pressure = 7.0e5;   ///< supply pressure; commands are clamped to [0, max], Pa, > 0
  double piston_area = 3.14e-4;  ///< A_p (20 mm bore), m^2, >= 0
  double spring_preload = 10.0;  ///< return-spring force of the single-acting cylinder, N, >= 0
  double friction_radius = 0.03; ///< r_f, pad radius from the joint axis, m, >= 0
  double mu_static = 0.9;        ///< mu_s (rubber pad on aluminium), >= mu_kinetic
  double mu_kinetic = 0.7;       ///< mu_k, >= 0
  bool operator==(const ChainPneumaticSpec&) const = default;  ///< field-by-field, exact
};

/// Antagonistic cables: one pair per channel (planar: one pair), through holes at cable_radius from
/// the backbone in every vertebra, attached to the tip vertebra, wound on the motor pulley.
struct ChainTendonSpec {
  double cable_radius = 0.025;   ///< r, hole distance from the backbone, m, > 0, < vertebra_radius
  double pretension = 10.0;      ///< T_0 of both cables at zero command, N, >= 0
  bool operator==(const ChainTendonSpec&) const = default;  ///< field-by-field, exact
};

/// DC motor + gearhead + pulley per channel, current-controlled (values of a 25 mm graphite-brush
/// motor with a 33:1 planetary gearhead). All friction is referred to the pulley shaft.
struct ChainMotorSpec {
  double torque_constant = 0.0302;        ///< k_t, N m / A, > 0
  double gear_ratio = 33.0;               ///< G (motor turns per pulley turn), > 0
  double pulley_radius = 0.01;            ///< r_p, m, > 0
  double current_limit = 3.0;             ///< |i| <= i_max, A, > 0
  double electrical_time_constant = 5e-4; ///< tau_e of the current loop, s, >= 0 (0: instantaneous)
  double coulomb_friction = 0.05;         ///< Coulomb friction at the pulley, N m, >= 0
  double viscous_friction = 1.0e-3;       ///< viscous friction at the pulley, N m s / rad, >= 0
  double friction_velocity = 0.05;        ///< pulley speed over which Coulomb friction ramps in, rad/s, > 0
  bool operator==(const ChainMotorSpec&) const = default;  ///< field-by-field, exact
};

/// Polymer thick-film curvature sensor on the upper element of each segment (paper §6), read through
/// a quarter Wheatstone bridge and an ADC. Law: R(kappa) = R0 exp(-beta kappa) (resistance falls as
/// curvature rises), bridge V = V_ex (R / (R + R0) - 1/2), counts = round(gain V / LSB) clamped to the
/// ADC range, LSB = 2 V_ref / 2^bits. See plant/chain/thick_film.hpp.
struct ChainThickFilmSpec {
  double length = 0.0;           ///< L_s, film length, m, >= 0; 0 = one vertebra spacing l / links
  double r0 = 10.0e3;            ///< R0, film resistance when straight, Ohm, > 0
  double beta = 0.1;             ///< sensitivity, m (gauge factor 10 x 10 mm offset), > 0
  double excitation = 5.0;       ///< V_ex, bridge supply, V, > 0
  double gain = 8.0;             ///< instrumentation amplifier gain (+-10 rad/m fills +-9.2 V), > 0
  double adc_range = 10.0;       ///< V_ref: the ADC reads [-V_ref, V_ref], V, > 0
  int adc_bits = 16;             ///< ADC resolution, 8..24
  bool operator==(const ChainThickFilmSpec&) const = default;  ///< field-by-field, exact
};

/// Time integration inside chain_step (see plant/chain/chain_step.hpp for why this scheme).
struct ChainIntegratorSpec {
  double theta = 0.5;            ///< theta-method parameter in [0.5, 1]: 0.5 implicit midpoint (2nd
                                 ///< order, no numerical damping), 1 backward-Euler-like (damped)
  double max_substep = 1.0e-3;   ///< chain_step(dt) splits dt into ceil(dt / max_substep) substeps, s, > 0
  int max_iterations = 30;       ///< fixed-point iterations per substep, >= 2
  double tolerance = 1.0e-11;    ///< fixed-point convergence on the velocity update, rad/s, > 0
  int max_halvings = 6;          ///< a substep that does not converge is retried at half size, >= 0
  bool operator==(const ChainIntegratorSpec&) const = default;  ///< field-by-field, exact
};

/// What the joint springs stand for (docs/chain_plant.md §1, "Joint springs").
enum class ChainJointSprings {
  kContinuum,  ///< the chain discretises a continuous backbone of rigidity EI (GJ): interior joints
               ///< k = EI / d, the clamp joint k = 2 EI / d (it spans half a spacing, from the clamp
               ///< to the first vertebra's centre). Vertebra i is then the midpoint rule for the
               ///< continuum angle at its centre (i + 1/2) d, masses at the centres: the polygon
               ///< converges to the elastica at second order in 1 / N (default)
  kGiven,      ///< a physical rig with given springs: every bending joint k = joint_stiffness
               ///< (required > 0), twist GJ / d; EI does not enter the springs. First order in 1 / N
               ///< as a model of a continuum
};

/// The auto gap (ChainSpec::gap < 0) as a fraction of the vertebra spacing: the rig's 15 mm at 24 links.
inline constexpr double kAutoGapFraction = 0.36;

struct ChainSpec;
/// The face gap in use for a vertebra spacing d: spec.gap, or kAutoGapFraction d when spec.gap < 0. m.
double chain_gap(const ChainSpec& spec, double spacing);

struct ChainSpec {
  int links = 24;                ///< N rigid vertebrae, >= 2 (scenario: plant.vertebrae, via chain_spec())
  int joint_dofs = 2;            ///< 3-D only: 2 (universal, bending) or 3 (spherical, + twist)
  // ---- mass ----
  double linear_density = 0.8;   ///< rho_b, vertebra mass = rho_b l / N (hardware lumped in), kg/m, > 0
                                 ///< (scenario: plant.rho_b, via chain_spec())
  double vertebra_radius = 0.03; ///< outer radius of the (solid-cylinder) vertebra, m, > 0
  double gap = -1.0;             ///< axial gap between neighbouring vertebra faces (the socket-pivot
                                 ///< sits in it), m, >= 0 (> 0 with tendons), < spacing; the body length
                                 ///< is spacing - gap. The faces touch at the bending angle
                                 ///< 2 atan(gap / (2 vertebra_radius)) (0.49 rad: 11.8 rad/m).
                                 ///< < 0 (default) = auto: kAutoGapFraction x spacing (15 mm at N = 24), so
                                 ///< the default stays valid for every N and the face-contact curvature
                                 ///< (contact angle / spacing, ~11.8 rad/m) does not change with N
  double tip_mass = 0.0;         ///< payload point mass at the tip, kg, >= 0
  // ---- springs and dampers (per joint, relative rotation of neighbouring vertebrae) ----
  ChainJointSprings joint_springs = ChainJointSprings::kContinuum;  ///< how k follows (below)
  double EI = 1.5;               ///< bending rigidity, N m^2 (continuum: k = EI / spacing, 2 EI / spacing
                                 ///< at the clamp joint), > 0
  double joint_stiffness = 0.0;  ///< k of every bending joint, N m / rad: > 0 with joint_springs = given,
                                 ///< must stay 0 (unset) with continuum
  double GJ = 1.15;              ///< torsion rigidity (3-DOF joints), N m^2; k_twist = GJ / spacing (continuum:
                                 ///< 2 GJ / spacing at the clamp joint), > 0
  double joint_damping = 0.75;   ///< viscous joint damping, N m s / rad, >= 0 (5 % in mode 1)
  double drag = 0.0;             ///< absolute angular damping per length (the PDE's b), N s / rad, >= 0
  // ---- actuation, friction, sensing, integration ----
  ChainActuator actuator = ChainActuator::kTendonMotor;
  ChainPneumaticSpec pneumatic;
  ChainTendonSpec tendon;
  ChainMotorSpec motor;
  ChainThickFilmSpec film;
  ChainIntegratorSpec integrator;
  // ---- gravity (scenario key plant.chain.gravity_direction; the base pose is plant.base_pose, both plants) ----
  std::vector<double> gravity_direction{0.0, 0.0, -1.0};  ///< world direction of gravity (3, non-zero), scaled to
                                                          ///< plant.g; plant.gravity = off switches it off

  bool operator==(const ChainSpec&) const = default;  ///< field-by-field, exact
};

}  // namespace tentacle
