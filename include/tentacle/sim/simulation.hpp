#pragma once
/// \file simulation.hpp
/// One run of a scenario: spec -> compile -> Model (immutable) -> make_data -> Data (all that changes) -> step.
///
///   ScenarioSpec spec = ...;                  // validated (scenario/validate.hpp)
///   const Model model = compile(spec);        // throws InputError on invalid input
///   Data data = make_data(model);             // allocates everything once
///   while (step(model, data) == RunStatus::kRunning) { ... }
///
/// `step` advances one integrator step dt:
///   1. phase bookkeeping: at a phase boundary, switch the lock layout (spec §3.3), design the phase's
///      controller from the design model (control/controller_design.hpp), declare its law to the plant, and
///      re-read the sensors on the new phase's sensing domain;
///   2. control, on the readings of the current state (taken at the end of the previous step, or by
///      make_data): a sampled controller (PhaseController, control/phase_controller.hpp: the same code a rig
///      loop runs) computes the torque from `Data::readings` only, then rate limit and saturation, held
///      between updates (zero-order hold). Its instants are global, aligned with the sensors' sample instants
///      (steps k with k % period == 0, sensors/sampler.hpp), plus the first step of the phase (a phase may
///      start between instants); the first command of a phase is computed when the phase begins (make_data
///      for the first: the t = 0 record is the limited command). A continuous controller (the paper's ideal
///      analogue law, ControlTiming::kContinuous) is applied inside the implicit integrator through its
///      LinearLaw composed with the sensor functionals; an open-loop phase follows its schedule (kHold: the
///      last command before the phase, held);
///   3. integrate the plant and check for non-finite or diverging values;
///   4. sense the new state: every sensor reads the plant through its own linear functional (exact), then
///      through its sampling model (rate, delay, noise, quantisation) into `Data::readings`.
/// After a failure the status stays failed and the data hold the last state reached.
/// A controller that fails (RunStatus::kControllerFailed): after every sampled command (step 2, and the first
/// command of a phase, make_data's included), when the law's Controller::failure() is non-empty or a component of
/// the command (of the plant's channels) is not finite, the run stops before integrating: d.status =
/// kControllerFailed, d.t_fail = d.t = the command's time, d.message = "controller '<name>' failed at t = <t> s:
/// <failure()>" (or "...: returned a non-finite torque (<theta>, <q>)"); the command is not applied (d.tau_cmd and
/// the applied torque keep their previous values) and the data hold the last valid state. make_data returns such a
/// data (no throw) when the first command fails. Only this failure path allocates (the message).
/// Allocation: `step` allocates nothing, with one documented exception: the step that begins a phase with a
/// theorem1/theorem2 controller designs it (the secant on the design model's statics, the gains, the ZOH
/// stability number: vectors and the law object), as make_data does for the first phase. An open-loop or
/// external phase begins without allocating. A real-time loop therefore begins its phases off the loop or
/// accepts that one design (milliseconds) at each controlled phase change (tests/conformance/).
///
/// Perturbations (sim/perturbation.hpp): between steps a caller may set a tip force (DistributedData::tip_force,
/// ChainInput::tip_force), a new target for the current phase's controller (a redesign, allocating like a phase
/// start) or a chain segment's pressure command (ChainInput::pressure, until the phase ends); they live in Data.
///
/// Plants: `plant.kind = distributed` integrates `Model::plant`; `plant.kind = chain` integrates the vertebra
/// chain `Model::chain` (plant/chain/) and uses `Model::plant` only as the controllers' design model (the
/// distributed model of the same scenario: the controllers are designed on the PDE and act on the chain).
/// Sensors read either plant through its BackboneBasis (nodes or vertebra spans); the chain adds one
/// thick-film curvature sensor per segment. The chain runs sampled controllers only.

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "tentacle/control/controller.hpp"
#include "tentacle/control/controller_design.hpp"
#include "tentacle/control/phase_controller.hpp"
#include "tentacle/plant/chain/chain_data.hpp"
#include "tentacle/plant/chain/chain_model.hpp"
#include "tentacle/plant/distributed_plant.hpp"
#include "tentacle/plant/torque_schedule.hpp"
#include "tentacle/sim/command_source.hpp"
#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sensing/angle_network.hpp"
#include "tentacle/sensing/backbone_basis.hpp"
#include "tentacle/sensing/readings.hpp"
#include "tentacle/sensing/sampler.hpp"
#include "tentacle/sensing/tip_curvature.hpp"
#include "tentacle/sim/warnings.hpp"

namespace tentacle {

/// A sensor functional stored densely over its non-zero range [begin, begin + values.size()).
struct SparseRow {
  int begin = 0;
  Eigen::VectorXd values;
  [[nodiscard]] double dot(const Eigen::VectorXd& x) const { return values.dot(x.segment(begin, values.size())); }
};
SparseRow make_sparse_row(const Eigen::VectorXd& dense);

/// One compiled phase.
struct PhaseModel {
  PhaseSpec spec;
  int layout = 0;                    ///< index into Model::plant.layouts
  std::int64_t first_step = 0;       ///< global index of the phase's first step
  std::int64_t n_steps = 0;
  double t_start = 0.0, t_end = 0.0; ///< s
  double sensing_begin = 0.0;        ///< s_a of the sensing domain (active part or 0 for NetworkDomain::kWhole)
  AngleNetworkModel network;         ///< weights on the phase's sensing domain, over the plant's samples
  AngleNetworkModel design_network;  ///< the same network over the design model's nodes (controller design)
  std::vector<SparseRow> network_rows;
  TorqueSchedule schedule;
  std::vector<double> pressures;      ///< chain: commanded segment pressures (PhaseSpec::pressure or the locks'), Pa
  int control_period_steps = 1;
  /// alpha of the Lyapunov function recorded as V: alpha* of the corrected certificate (spec §7.2, §7.4) where
  /// it holds, else of the printed one, else 0 (control/check_gains.hpp)
  Channels lyapunov_alpha{0.0, 0.0};
};

struct Model {
  ScenarioSpec spec;
  DistributedModel plant;            ///< the distributed plant; with the chain, the controllers' design model
  bool is_chain = false;             ///< plant.kind == chain
  ChainModel chain;                  ///< the vertebra chain (is_chain)
  int n_films = 0;                   ///< thick-film sensors (chain: one per segment)
  BackboneBasis basis;               ///< the plant's samples as seen by the sensors
  std::vector<PhaseModel> phases;
  TipCurvatureModel tip;
  SparseRow tip_row;
  int n_sensors = 0;                 ///< angle network sensors (0 when disabled)
  bool has_network = false, has_tip = false;
  std::int64_t total_steps = 0;
  double t_end = 0.0;                ///< s
};

enum class RunStatus { kRunning, kFinished, kNonFinite, kDiverged, kDesignFailed, kSolverFailed, kInterrupted,
                       kControllerFailed };
const char* to_string(RunStatus s);

/// What the phase's controller design produced (for outputs and diagnostics).
struct PhaseDesign {
  ControllerKind kind = ControllerKind::kNone;
  Theorem1Design t1;
  Theorem2Design t2;
  Channels alpha{0.0, 0.0};  ///< alpha of the Lyapunov function V recorded along the run (gain certificate)
  /// Spectral radius of the sampled loop's zero-order-hold map over one control period, on the design model
  /// linearised about the phase's start state: the Jacobian (forward differences, step 1e-7 rad) of
  /// x_k -> x_{k+1} with x = (w, v) on the free nodes, where the law reads the design model's sensors exactly
  /// (ideal, undelayed: the film rate as the exact rate) at t_k, holds its command (no limits), and the real
  /// plant integrator advances one period. > 1: the sampled loop is unstable (a warning). NaN where not
  /// computed: continuous timing, no controller, an external controller, all segments locked, and chain runs
  /// (there the design model is not the plant simulated: its map does not predict the chain's loop).
  double zoh_spectral_radius = std::numeric_limits<double>::quiet_NaN();
};

struct Data {
  DistributedData plant;             ///< the distributed plant's state (unused but allocated with the chain)
  ChainData chain;                   ///< the chain's state (is_chain)
  ChainInput chain_input;            ///< torque command and segment pressures held over a chain step
  std::array<Eigen::VectorXd, 2> chain_w, chain_v;  ///< vertebra angles and rates: the chain's sensor samples
  double t = 0.0;                    ///< s
  Readings exact;                    ///< ideal readings of the current state
  Readings readings;                 ///< delivered readings (after the sampling model): the controller's input
  SampledBank network_bank, tip_bank, film_bank;
  Rng rng;
  PhaseController control;           ///< the current phase's controller: law (designed or external) and limits
  std::vector<Controller*> external; ///< the caller's controllers per phase (ExternalControllers), not owned
  LinearLaw law;
  std::array<Eigen::VectorXd, 2> fb_a, fb_b;  ///< continuous law composed with the sensors (n_nodes)
  bool continuous = false;
  Channels tau_cmd{0.0, 0.0};        ///< held command of a sampled controller (or a held open-loop phase), N m
  bool hold = false;                 ///< the current phase holds tau_cmd open loop (TorqueScheduleSpec::kHold)
  std::int64_t cmd_step = -1;        ///< step at which the last sampled command was issued
  std::vector<PhaseDesign> designs;  ///< one per phase begun
  std::vector<double> buffer;        ///< exact signals handed to the sampling banks
  std::int64_t film_last_step = -1;  ///< step of the last film sample (for the rate difference)
  FilmRateEstimator film_rate;       ///< the films' rate estimate (Readings::film_kappa_rate)
  int phase = -1;
  std::int64_t step = 0;             ///< steps taken
  RunStatus status = RunStatus::kRunning;
  std::string message;               ///< why the run stopped (failures, a controller's included)
  double t_fail = 0.0;               ///< s
  Warnings warnings;                 ///< runtime warnings so far (sim/warnings.hpp; check_warnings)
  CommandSource* command_source = nullptr;  ///< replaces every command when set (sim/command_source.hpp), not owned
  int source_period_steps = 1;       ///< the source's instants: k % source_period_steps == 0 and phase starts
};

// A Data holds no pointer into itself (the plant owns its feedback rows by value): it can be moved, e.g. into a
// std::vector, between steps, and the moved-to Data continues the run bit for bit (tests/sim/data_move_test.cpp).
static_assert(std::is_nothrow_move_constructible_v<Data> && std::is_nothrow_move_assignable_v<Data>,
              "Data must be nothrow movable");
// A Data can be copied (a branch of a run: the copy continues bit for bit like the original); the copy shares the
// caller's external controllers until rebind_external gives it its own.
static_assert(std::is_copy_constructible_v<Data> && std::is_copy_assignable_v<Data>, "Data must be copyable");

/// Compiles a validated spec (validation runs again here; InputError lists every problem).
Model compile(const ScenarioSpec& spec);
/// The caller's controllers for phases with controller.kind = external: one entry per phase (null for the
/// others), not owned, each outliving the run. Its `compute` gets the phase's Readings (as a designed law does)
/// and must not allocate; the phase's limits apply to its commands; it runs sampled at controller.rate_hz.
using ExternalControllers = std::vector<Controller*>;

/// Allocates and initialises (state at t = 0, first phase begun, sensors read once, the first command issued).
/// A first phase whose design or first command fails gives a Data already stopped (kDesignFailed,
/// kControllerFailed: status, message, t_fail = 0), not an exception.
/// Throws InputError naming the phase when a phase has controller.kind = external (the CLI cannot supply one).
Data make_data(const Model& m);
/// The same with the caller's controllers. Throws std::invalid_argument when `external` has neither 0 nor
/// m.phases.size() entries, when a phase of kind external has none, or another kind has one (expected vs got).
Data make_data(const Model& m, const ExternalControllers& external);

/// The state as one flat vector (the run's time and sampled controller state are not part of it):
///   distributed plant: per channel ch < n_channels (theta, then q): w (n_nodes, rad), then v (n_nodes, rad/s),
///                      i.e. [w_theta, v_theta, w_q, v_q], size 2 n_channels n_nodes;
///   chain:             joint angles q (n_dof, rad), joint rates v (n_dof, rad/s), segment pressures (n_segments,
///                      Pa), motor currents (2, A), size 2 n_dof + n_segments + 2.
/// state_size(m) gives the size.
std::size_t state_size(const Model& m);
std::vector<double> get_state(const Model& m, const Data& d);
/// Sets the state from the layout above and makes the data consistent with it: frozen (locked) nodes keep no
/// rate (set to 0), the locked part's shape is re-taken from the new state, SBDF2's history is dropped
/// (restart_history: the next step is one-step), the sensors are re-read (Readings at the current time) and a
/// continuous law's torque re-evaluated. The held sampled command is kept until the next control instant.
/// Throws std::invalid_argument on a wrong size (expected vs got) or a run that has stopped. Not for the loop
/// (may allocate).
void set_state(const Model& m, Data& d, std::span<const double> state);
/// Gives `d` other caller's controllers (e.g. a copy of the data gets copies of the originals): the same shape
/// and rules as make_data's `external`; the current phase's attached law is replaced, its limits and last command
/// kept. Throws std::invalid_argument as make_data does.
void rebind_external(const Model& m, Data& d, const ExternalControllers& external);
/// Takes every command from `source` from the next step on (sim/command_source.hpp), at the instants
/// k % period_steps == 0 and each phase's first step; null detaches (back to the phases' laws). The next step is an
/// instant if its index is one (a command issued at the current step by the law is asked of the source again).
/// Throws std::invalid_argument when period_steps < 1 (expected vs got).
void attach_command_source(Data& d, CommandSource* source, int period_steps);
/// One step, as described above. Returns the status after the step.
RunStatus step(const Model& m, Data& d);
/// The design model's node angles (per channel, n_nodes) for the plant's sensor samples `samples` (per channel:
/// distributed, the node angles themselves; chain, the vertebra angles, sampled at the nodes by the vertebra
/// holding each node; a planar arm's unused channel is the design model's initial shape). Allocates.
std::array<Eigen::VectorXd, 2> design_state(const Model& m, const std::array<Eigen::VectorXd, 2>& samples);
/// The Theorem 2 sensor of `c` as a functional of the design model's nodes (n_nodes): the tip sensor's chord, or
/// the thick film of c.film_segment on the chain. Allocates.
Eigen::VectorXd design_reading(const Model& m, const ControllerSpec& c);
/// Designs phase p's controller into `pc` (PhaseController::design with the phase's controller, layout, design
/// network and period, the design state of `samples` and, for Theorem 2, design_reading) as the run does when
/// the phase begins: the one copy of that step, for the simulation and a rig's control runtime
/// (rig/control_runtime.hpp). pc keeps its last command (the rate limit's start). Returns pc.ok(); allocates (off
/// the loop). Throws std::invalid_argument for a phase of kind external.
bool design_phase(const Model& m, int p, const std::array<Eigen::VectorXd, 2>& samples, PhaseController& pc);
/// Time of the data, s.
inline double time_of(const Data& d) { return d.t; }
/// The angle samples the sensors read (distributed: node angles; chain: vertebra angles), channel ch.
const Eigen::VectorXd& sample_angles(const Model& m, const Data& d, int ch);
const Eigen::VectorXd& sample_rates(const Model& m, const Data& d, int ch);
/// The torque applied at the arm's end now, N m (chain: what the actuator delivers).
Channels applied_torque(const Model& m, const Data& d);

}  // namespace tentacle
