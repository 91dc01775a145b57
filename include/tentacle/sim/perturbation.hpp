#pragma once
/// \file perturbation.hpp
/// Changing a run's physics between steps: a push at the tip, a new target curvature for the current phase's
/// controller, a segment locked or released. The browser viewer's live commands (view/live_stream.hpp) and their
/// replay (`tentacle run --commands`, view/command_log.hpp) are these calls; so can any caller of the C++ API be.
///
///   Data d = make_data(model);
///   while (step(model, d) == RunStatus::kRunning)
///     if (d.step == 500) set_tip_force(model, d, {0.0, 0.0, -0.2});   // from step 501 on
///
/// When: every function acts on the state `d` holds between two steps (after step() returned, or before the first
/// one) and takes effect in the next step; d.step then is the step index the change is logged at. Nothing is
/// recorded by the call itself; the run loop offers the moment through PerturbationSource (below, RunControl).
/// Model stays immutable: what changes lives in Data (copied and moved with it, so a copy continues perturbed).
///
/// Results: a PerturbResult, never an exception, for anything a user can send (a command from the viewer's page that
/// cannot apply is a message back, not a crash): ok, or not ok with `message` saying why; nothing is changed then.
/// A run that has stopped (d.status != kRunning) refuses every call.
///
/// Allocation: set_tip_force and set_segment_lock allocate nothing when they succeed (the live loop stays
/// allocation-free). set_target redesigns the phase's controller and allocates, as a phase start does
/// (sim/simulation.hpp's one documented exception).

#include <Eigen/Core>
#include <string>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

struct Model;
struct Data;

/// The outcome of a perturbation: ok, or why it was refused (nothing changed).
struct PerturbResult {
  bool ok = true;
  std::string message;  ///< empty when ok
};

/// A point force at the tip (s = l), world frame, N, held from the next step on until it is set again (zero
/// releases it), across phase boundaries too (a push is not the phase's). The same load a scenario's
/// `loads: [{kind: point, force: F}]` entry at the tip is:
///   - chain: a wrench on the last vertebra at s = l (ChainInput::tip_force, base coordinates);
///   - distributed plant: the generalised force on the node angles of the tip resultant, R . dt/d omega_ch(s_i) at
///     every node (DistributedData::tip_force, base coordinates; plant/loads.hpp set_distributed_loads); a planar arm
///     feels its components in the base x-z plane only.
/// Refused: a non-finite component; a stopped run.
PerturbResult set_tip_force(const Model& m, Data& d, const Eigen::Vector3d& force_world_N);
/// The tip force in effect, world frame, N.
Eigen::Vector3d tip_force(const Model& m, const Data& d);

/// A new target curvature `kappa` (rad/m, per channel; a planar arm ignores kappa[1]) for the current phase's
/// controller, which is redesigned at the current state exactly as a phase start designs it (the design's secant,
/// gains and tau_d, control/controller_design.hpp) with the phase's controller spec changed in one field:
///   - theorem2: controller.kappa_tip, i.e. kappa_d(l);
///   - theorem1 whose target is a constant curvature (target.kind = constant_curvature): target.kappa (a relative
///     target takes omega(s_a) of the current state, the redesign being a new start).
/// The controller keeps its limits and its last command (the rate limit's start); a sampled law gives its first
/// new command at its next instant, a continuous one at once (its law declared to the plant again). The phase's
/// design record (Data::designs.back(): the Monitor's and metrics' error columns) is the new design's;
/// zoh_spectral_radius keeps the phase start's value. At the next phase boundary the next phase's own controller
/// takes over (the new target is not carried on). Allocates (the design).
/// Refused: a phase without such a controller (open loop, external, a Theorem 1 target that is not a constant
/// curvature), a non-finite kappa, a design that fails (the old controller stays), a stopped run.
PerturbResult set_target(const Model& m, Data& d, const Channels& kappa);

/// Locks (true) or releases (false) segment `segment` (1-based) from the next step on.
///   - chain: the segment's pneumatic pressure command, plant.chain.pneumatic.max_pressure or 0, replaces the
///     phase's (PhaseSpec::pressure or its locks) until the phase ends or another lock command changes it; at the
///     next phase boundary the next phase's own pressures take over. The pressure follows its pneumatic dynamics
///     (plant.chain.pneumatic), the controller's design model keeps the phase's lock pattern. No allocation.
///   - distributed plant: refused. Its locks are lock layouts (prefix/suffix/all patterns with their factored
///     operators) compiled per phase into the immutable Model; a pattern made at command time is not one of them.
/// Refused: a segment outside 1..plant.segments, the distributed plant, a stopped run.
PerturbResult set_segment_lock(const Model& m, Data& d, int segment, bool locked);

/// What the run loop (sim/run.hpp, RunControl::perturbation) calls between steps so that a caller may perturb the
/// run: once after the observers' on_start, then after every step that leaves the run running, after the observers'
/// on_step. d.step is the number of steps taken; what apply() changes takes effect in the next step. It runs inside
/// the loop: an implementation that wants the loop allocation-free must allocate nothing when it has nothing to do.
class PerturbationSource {
 public:
  virtual ~PerturbationSource() = default;
  virtual void apply(const Model& m, Data& d) = 0;
};

}  // namespace tentacle
