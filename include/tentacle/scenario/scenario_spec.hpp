#pragma once
/// \file scenario_spec.hpp
/// The validated description of one run: what a scenario file says, with every default filled in.
///
/// A scenario file (YAML, see `io/scenario_yaml.hpp`) is read into a `ScenarioSpec`; `validate()`
/// (`scenario/validate.hpp`) lists every problem at once; `compile()` (`sim/simulation.hpp`) turns a
/// valid spec into an immutable model. Plain structs only: no YAML here, so the core stays Eigen-only.
///
/// Units are SI throughout. Angles are the paper's continuum angles omega = (theta, q) of (2.1), in rad;
/// arc length s in m, 0 at the base. The rest configuration is straight and vertical, omega_r = (pi/2, pi/2)
/// (spec §1). Index 0 of every `Channels` array is the theta channel, index 1 the q channel.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "tentacle/plant/chain_spec.hpp"

namespace tentacle {

/// One value per channel: [0] theta, [1] q.
using Channels = std::array<double, 2>;

/// Which plant is simulated (issue 4 adds the chain).
enum class PlantKind { kDistributed, kChain };
/// Base boundary condition of the PDE (spec §3.2). kClamped: omega(t, 0) = omega_r (default);
/// kNeumann: omega_s(t, 0) = 0, the paper's printed (3.3).
enum class BaseCondition { kClamped, kNeumann };
/// The term h(omega) of (3.1) (spec §3.3). kPaper: h_theta = rho_b g A int_0^s cos(theta) sin(q);
/// kPhysical: h = -dV/domega = -rho_b g (l - s) cos(theta) sin(q); kOff: h = 0.
enum class GravityModel { kPaper, kPhysical, kOff };
/// Time integrator of the distributed plant (details: tentacle/plant/distributed_plant.hpp). kArs222:
/// L-stable IMEX Runge-Kutta ARS(2,2,2) (implicit linear part, explicit gravity), second order, two stages;
/// kSbdf2: IMEX BDF2 (SBDF2), second order, one implicit stage and one gravity evaluation per step, restarting
/// with an ARS222 step at phase changes and torque jumps; kRk4: classical explicit RK4, for cross-checks at
/// small dt.
enum class IntegratorScheme { kArs222, kSbdf2, kRk4 };

/// Per-channel PDE coefficients of (3.1), all per unit length (spec §1, erratum E19).
struct ChannelParams {
  double I_rho = 1.0e-3;  ///< rotational inertia density, kg m, > 0
  double EI = 0.1;        ///< bending stiffness, N m^2, > 0
  double b = 0.06;        ///< viscous damping, N s/rad, >= 0
  double c = 8.5e-2;      ///< the C coefficient, N/rad, >= 0 (sign set by PlantSpec::c_sign)

  bool operator==(const ChannelParams&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// Initial shape omega(0, s); the arm always starts at rest (omega_t = 0).
struct InitialShapeSpec {
  enum class Kind { kStraight, kConstantCurvature, kMode, kTable };
  Kind kind = Kind::kStraight;
  Channels kappa{0.0, 0.0};      ///< kConstantCurvature: omega = omega_r + kappa s, rad/m
  int mode = 1;                  ///< kMode: mode number n >= 1 of the linear free problem
  Channels amplitude{0.0, 0.0};  ///< kMode: omega = omega_r + amplitude phi_n(s), rad
  std::vector<double> s;         ///< kTable: arc lengths, strictly increasing, covering [0, l], m
  std::vector<double> theta;     ///< kTable: theta at s, rad (linear interpolation)
  std::vector<double> q;         ///< kTable: q at s, rad (empty: q = pi/2)

  bool operator==(const InitialShapeSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// The distributed plant (3.1)-(3.3) and the arm geometry shared by every plant.
/// Pose of the clamp in the world frame (both plants). The arm's angles (theta, q) and its rest
/// omega_r = (pi/2, pi/2) are in the base frame; world = position + R(rotation) * base. Physical
/// gravity and loads act in the world frame (docs/loads.md).
struct BasePoseSpec {
  std::vector<double> position{0.0, 0.0, 0.0};  ///< world position of the clamp (3), m
  std::vector<double> rotation{0.0, 0.0, 0.0};  ///< world_R_base as a rotation vector (3), rad; 2-D: about Y only
  bool operator==(const BasePoseSpec&) const = default;  ///< field-by-field, exact
};

struct PlantSpec {
  PlantKind kind = PlantKind::kDistributed;
  double length = 1.0;                      ///< l, m, > 0
  int dimension = 2;                        ///< 2: planar XOZ, theta only, q = pi/2; 3: theta and q
  BaseCondition base = BaseCondition::kClamped;
  int c_sign = +1;                          ///< sigma_C of spec §3.1: +1 (paper, default) or -1 (restoring)
  GravityModel gravity = GravityModel::kPaper;
  ChannelParams theta;                      ///< theta-channel coefficients
  ChannelParams q;                          ///< q-channel coefficients (spec §8: assumed equal to theta)
  double rho_b = 0.8;                       ///< linear density, kg/m, >= 0
  double g = 10.0;                          ///< gravitational acceleration, m/s^2, >= 0
  double area = 4.0e-4;                     ///< section area A, m^2, >= 0 (paper gravity only)
  std::vector<double> segments{0.5, 1.0};   ///< segment end points s_1 < ... < s_K = l, m
  int vertebrae = 24;                       ///< vertebrae along the arm (sensing length default l/vertebrae)
  int nodes = 96;                           ///< N: grid intervals over [0, l] (N + 1 nodes), >= 8
  InitialShapeSpec initial;
  ChainSpec chain;                          ///< used when kind == kChain (issue 4)
  BasePoseSpec base_pose;                   ///< the clamp's world pose (both plants; identity = vertical at 0)

  bool operator==(const PlantSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// Time stepping and the numerical-failure guard.
struct IntegratorSpec {
  IntegratorScheme scheme = IntegratorScheme::kSbdf2;  ///< SBDF2: half ARS222's cost at the same accuracy target
  double dt = 1.0e-3;           ///< s, > 0; every phase duration and sample period is a multiple of it
  double max_angle = 1.0e3;     ///< |omega| above this (rad) stops the run as diverged

  bool operator==(const IntegratorSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// Sampling model shared by every sensor. Off by default: a reading every step, exact.
struct SamplingSpec {
  double rate_hz = 0.0;         ///< sample rate; 0 = every integrator step. 1/rate a multiple of dt
  double delay = 0.0;           ///< transport delay, s, >= 0, a multiple of dt
  double noise_std = 0.0;       ///< Gaussian noise on each value reading (its unit), >= 0
  double rate_noise_std = 0.0;  ///< Gaussian noise on each rate reading (unit/s), >= 0
  double quantization = 0.0;    ///< quantisation step of value readings (its unit), 0 = none

  bool operator==(const SamplingSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// The angle-sensor network of Problem A (spec §4.1): sensor i reads y_i = int chi^i omega ds with the
/// cosine weight chi^i of (3.11), support width `width` = rho/j, Lambda = pi^2 / width^2.
struct AngleNetworkSpec {
  bool enabled = true;
  std::vector<double> positions{0.0, 0.5, 1.0};  ///< xi_i in [0, l], strictly increasing, m
  double width = 0.12012;                        ///< w = rho / j, m, > 0 (Lambda = 684 at 0.12012)
  enum class Reading { kIntegral, kPoint };
  Reading reading = Reading::kIntegral;          ///< kPoint: y_i = omega(xi_i) int chi^i ds
  SamplingSpec sampling;

  bool operator==(const AngleNetworkSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// The tip curvature sensor of Problem B (spec §4.2): kappa_m = (omega(l) - omega(l - L_s)) / L_s.
struct TipCurvatureSpec {
  bool enabled = true;
  double length = 0.0;          ///< L_s, m; 0 = one vertebra, l / vertebrae
  SamplingSpec sampling;

  bool operator==(const TipCurvatureSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// The thick-film curvature sensors of the vertebra chain (one per segment, plant/chain/thick_film.hpp; the
/// film parameters are plant.chain.film). Their rate reading is not measured: it is the backward difference of
/// successive delivered readings, low-pass filtered with time constant rate_filter (s; 0 = unfiltered).
struct FilmSensorSpec {
  double rate_filter = 0.01;
  SamplingSpec sampling;
  bool operator==(const FilmSensorSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

struct SensorsSpec {
  AngleNetworkSpec angle_network;
  TipCurvatureSpec tip_curvature;
  FilmSensorSpec film;

  bool operator==(const SensorsSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// A desired shape omega^lit(s) for Theorem 1.
struct TargetShapeSpec {
  enum class Kind { kConstantCurvature, kVertebrae, kTable };
  Kind kind = Kind::kConstantCurvature;
  /// kConstantCurvature: omega^lit = omega_0 + kappa (s - s_a), with omega_0 = omega_r (relative = false)
  /// or omega_0 = omega(s_a) at the start of the phase (relative = true, spec §8 Sequence 2).
  Channels kappa{0.0, 0.0};
  bool relative = false;
  /// kVertebrae: theta_i^d (and q_i^d) at s_i = i l / n, i = 1..n (n = list size), linear in between,
  /// omega_r at s = 0 (spec §8 Sequence 1). Empty q: q = pi/2.
  std::vector<double> theta;
  std::vector<double> q;
  std::vector<double> s;        ///< kTable: arc lengths (with theta, q as values)

  bool operator==(const TargetShapeSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// kExternal: a law supplied by the caller of the C++ API (a Controller*, sim/simulation.hpp: ExternalControllers),
/// sampled, with the phase's limits; the CLI cannot supply one.
enum class ControllerKind { kNone, kTheorem1, kTheorem2, kExternal };
/// Theorem 1 desired state (spec §6.1).
enum class DesiredMode { kWsvEquilibrium, kLiteral, kTipEquilibrium };
/// Theorem 2 desired torque (spec §5.2 rule: tau_d is the equilibrium torque of the plant simulated):
/// kPde: tau_d = EI kappa_d(l), the distributed plant's tip condition (3.46); kReduced: (A3.1) of the reduced
/// model (3.47); kEquilibrium: the torque under which the design model's static shape gives the sensor the
/// reading kappa_d (secant on the statics: includes gravity and a sensor away from the tip, e.g. a film).
enum class TauDesired { kPde, kReduced, kEquilibrium };
/// How the controller is coupled to the plant. kSampled: evaluated every 1/rate_hz on the sensor
/// readings, torque held (zero-order hold). kContinuous: the ideal analogue controller of the paper,
/// evaluated inside the implicit integrator (needs exact, undelayed sensors and a linear law).
enum class ControlTiming { kSampled, kContinuous };
/// Which sensors the Theorem 1 weighted state uses once segments are locked (spec §4.1).
enum class NetworkDomain { kActive, kWhole };

struct ControllerSpec {
  ControllerKind kind = ControllerKind::kNone;
  Channels k1{20.0, 20.0};      ///< Theorem 1: k1, N/rad (tau = G k1 Delta omega~, G in m); Theorem 2: K1, N m^2/rad; >= 0
  Channels k2{8.0, 8.0};        ///< Theorem 1: k2, N s/rad; Theorem 2: K2, N m^2 s/rad; >= 0
  TargetShapeSpec target;       ///< Theorem 1 literal target
  DesiredMode desired = DesiredMode::kWsvEquilibrium;
  NetworkDomain network = NetworkDomain::kActive;
  Channels kappa_tip{0.0, 0.0}; ///< Theorem 2: kappa_d(l), rad/m
  TauDesired tau_desired = TauDesired::kPde;
  int film_segment = 0;         ///< Theorem 2 reads: 0 the tip curvature sensor; k >= 1 the thick-film sensor on
                                ///< segment k (vertebra chain only; the experiment of Section 6)
  ControlTiming timing = ControlTiming::kSampled;
  double rate_hz = 1000.0;      ///< kSampled: control rate; 1/rate a multiple of dt
  double torque_limit = 0.0;    ///< |tau| <= limit per channel, N m; 0 = off
  double torque_rate_limit = 0.0; ///< |dtau/dt| <= limit, N m / s; 0 = off
  double M = 10.0;              ///< uncertainty bound of Assumption 1, for check-gains, >= 0

  bool operator==(const ControllerSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// Open-loop boundary torque tau(t) per channel; times relative to the phase start.
struct TorqueScheduleSpec {
  /// kHold: the last command applied before the phase, held through it (an open-loop phase after a controlled one)
  enum class Kind { kConstant, kStep, kRamp, kHold };
  Kind kind = Kind::kConstant;
  Channels value{0.0, 0.0};     ///< kConstant
  double at = 0.0;              ///< kStep: switch time, s
  Channels before{0.0, 0.0};    ///< kStep
  Channels after{0.0, 0.0};     ///< kStep
  double start = 0.0;           ///< kRamp: ramp start, s
  double end = 1.0;             ///< kRamp: ramp end, s, > start
  Channels from{0.0, 0.0};      ///< kRamp: value up to start
  Channels to{0.0, 0.0};        ///< kRamp: value from end on

  bool operator==(const TorqueScheduleSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// One phase of the run: its duration, which segments are locked, and what sets the torque.
struct PhaseSpec {
  std::string name;
  double duration = 4.0;        ///< s, > 0, a multiple of dt
  std::vector<int> locked;      ///< 1-based segment indices locked during the phase (spec §3.3)
  /// Chain plant: commanded pneumatic gauge pressure per segment, Pa (empty: plant.chain.pneumatic.max_pressure
  /// on the locked segments, 0 elsewhere). The design model (controller design) uses `locked`.
  std::vector<double> pressure;
  TorqueScheduleSpec torque;    ///< used when controller.kind == kNone
  ControllerSpec controller;    ///< the scenario-level controller with this phase's overrides merged

  bool operator==(const PhaseSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

struct OutputSpec {
  double sample_every = 1.0e-3;        ///< timeseries.csv row spacing, s; 0 = every step
  std::vector<double> snapshots;       ///< shapes.csv snapshot times, s (phase-independent, from t = 0)
  double snapshot_every = 0.0;         ///< in addition, a snapshot every this many s; 0 = off
  bool timeseries = true;              ///< write timeseries.csv; false for sweeps (summary.json stays complete)

  bool operator==(const OutputSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// A cylinder in the world (the coil of Problem B wraps around it): drawn in the figures, not simulated (no
/// contact); its axis follows the target coil (python/tentacle/plot/arm.py).
struct CylinderSpec {
  double radius = 0.0;                 ///< m, >= 0; 0 = none
  bool operator==(const CylinderSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// A rigid object in the world (issue 13; docs/contact.md). World frame, SI. With contact = true the chain plant
/// keeps the arm out of it (unilateral contact, Coulomb friction); contact = false only draws it.
struct WorldObjectSpec {
  enum class Kind { kPlane, kSphere, kCylinder };
  Kind kind = Kind::kPlane;
  std::string name;                        ///< label of its output columns, [a-z0-9_]; empty: object<i>
  std::vector<double> point{0.0, 0.0, 0.0};   ///< plane: a point on it; sphere: centre; cylinder: a point on the
                                              ///< axis (finite: the middle of the axis) (3), m
  std::vector<double> normal{0.0, 0.0, 1.0};  ///< plane: outward normal (3, non-zero; normalised); the arm stays on its side
  std::vector<double> axis{0.0, 1.0, 0.0};    ///< cylinder: axis direction (3, non-zero; normalised)
  double radius = 0.0;                     ///< sphere, cylinder: m, > 0
  double length = 0.0;                     ///< cylinder: axis length, m, >= 0; 0 = infinite (finite: rounded ends)
  double friction = 0.5;                   ///< Coulomb coefficient mu, >= 0 (static = kinetic)
  bool contact = true;                     ///< false: drawn only, not simulated
  bool operator==(const WorldObjectSpec&) const = default;  ///< field-by-field, exact
};

/// The contact solver (projected Gauss-Seidel at velocity level, docs/contact.md) and the arm's contact radius.
struct ContactSpec {
  int max_iterations = 100;                ///< Gauss-Seidel sweeps per solve, >= 1 (the cap; hitting it is a warning)
  double tolerance = 1.0e-8;               ///< converged when no contact velocity changes by more than this in a sweep, m/s, > 0
  double drift_rate = 0.2;                 ///< fraction of a penetration removed per substep, [0, 1]
  double margin = 0.01;                    ///< gap below which a (vertebra, object) pair enters the solve, m, >= 0
  std::vector<double> arm_radius;          ///< the arm's radius per segment, m (> 0); empty: plant.chain.vertebra_radius
  bool operator==(const ContactSpec&) const = default;  ///< field-by-field, exact
};

/// World geometry around the arm.
struct WorldSpec {
  CylinderSpec cylinder;                   ///< drawn only (Problem B's figures); world.objects supersedes it
  std::vector<WorldObjectSpec> objects;    ///< objects the arm touches (or, contact = false, that are drawn)
  ContactSpec contact;
  bool operator==(const WorldSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// Resource limits, checked by validate() before a run starts, with overflow-checked arithmetic
/// (docs/input_limits.md). A scenario above one is refused naming the limit; raise it in the file
/// (`limits: {max_steps: ...}`) or with `--set limits.max_steps=...`.
struct LimitsSpec {
  unsigned long long max_steps = 100000000;        ///< integrator steps over all phases (also bounds every period in steps)
  unsigned long long max_rows = 2000000;           ///< timeseries.csv rows
  unsigned long long max_snapshot_rows = 2000000;  ///< shapes.csv rows (snapshots x nodes per snapshot)
  unsigned long long max_nodes = 100000;           ///< plant.nodes
  unsigned long long max_links = 10000;            ///< plant.vertebrae on a chain run (its rigid links)
  unsigned long long max_phases = 10000;           ///< entries of phases
  unsigned long long max_sensors = 1000;           ///< sensors.angle_network.positions (when enabled)
  /// sensor weights compiled, phases x sensors x (plant.nodes + 1) doubles (8 bytes each)
  unsigned long long max_sensor_weights = 50000000;
  bool operator==(const LimitsSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

/// The control runtime's safety rules on a rig (`tentacle rig control`, rig/control_runtime.hpp; docs/rig.md).
/// Ignored by `tentacle run`.
struct RigSpec {
  enum class SafeState { kZeroCurrent, kLockAll, kHoldTorque };
  enum class Recovery { kStaySafe, kResume };
  int watchdog_periods = 3;           ///< K: no new valid sensor frame for K periods -> safe state, >= 1
  SafeState safe_state = SafeState::kZeroCurrent;  ///< zero_current (no motor current; pressures as commanded),
                                                   ///< lock_all (zero current, every segment at max_pressure),
                                                   ///< hold_torque (the last command held; pressures as commanded)
  Recovery recovery = Recovery::kStaySafe;  ///< stay_safe (until restarted) or resume (the law again after
                                            ///< recovery_periods periods with nothing wrong)
  int recovery_periods = 10;          ///< >= 1
  int deadline_budget = 3;            ///< consecutive missed deadlines tolerated; one more -> safe state, >= 0
  int stuck_frames = 25;              ///< frames in a row of a stuck sensor -> safe; 0 = off: rate readings
                                      ///< bit-identical while the angle samples move, or a film that disagrees with
                                      ///< the curvature its span's angle samples give by > max_film_disagreement
                                      ///< (a film whose converter clipped is not compared)
  double max_film_disagreement = 0.5; ///< rad/m (a film's calibration, quantisation and lag stay well below)
  double max_reading_step = 0.05;     ///< an angle-network reading's change over one frame beyond what its rate
                                      ///< readings predict (trapezoid), rad m; more is a spike; 0 = off
  double max_curvature_step = 1.0;    ///< the same for the tip curvature; a film's jump itself, rad/m; 0 = off
  double current_limit = 0.0;         ///< |motor current set-point| <= this, A; 0 = plant.chain.motor.current_limit
  double lockstep_timeout = 2.0;      ///< lockstep: wall time a frame may take before the exchange is missed, s, > 0
  bool operator==(const RigSpec&) const = default;  ///< field-by-field, exact
};

/// One external load, constant in time, in the world frame (docs/loads.md).
struct LoadSpec {
  enum class Kind { kPoint, kDistributed };
  Kind kind = Kind::kPoint;
  double s = -1.0;        ///< point: arc length where the force acts, m, in [0, l]; < 0 = the tip l (default)
  double s_begin = 0.0;   ///< distributed: start of the loaded interval, m, in [0, l]
  double s_end = -1.0;    ///< distributed: end, m, in (s_begin, l]; < 0 = the tip l (default)
  std::vector<double> force{0.0, 0.0, 0.0};  ///< world force (3): N (point) or N/m (distributed)
  bool operator==(const LoadSpec&) const = default;  ///< field-by-field, exact
};

struct ScenarioSpec {
  std::string name = "unnamed";
  std::string description;
  unsigned long long seed = 1;         ///< seeds every noise source
  PlantSpec plant;
  IntegratorSpec integrator;
  SensorsSpec sensors;
  ControllerSpec controller;           ///< defaults for every phase (phases may override fields)
  std::vector<PhaseSpec> phases;
  OutputSpec output;
  WorldSpec world;
  LimitsSpec limits;
  std::vector<LoadSpec> loads;         ///< external loads on the arm (both plants), constant in time
  RigSpec rig;                         ///< the control runtime's safety rules on a rig (ignored offline)

  bool operator==(const ScenarioSpec&) const = default;  ///< field-by-field, exact (round-trip tests)
};

}  // namespace tentacle
