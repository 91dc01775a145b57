#pragma once
// Private pieces of the step pipeline shared by simulation.cpp and sensing_pipeline.cpp.
#include "tentacle/sim/simulation.hpp"

namespace tentacle::internal {

/// Reads every sensor of the current state (exact functionals, then the sampling banks) into
/// d.exact and d.readings. No allocation.
void sense(const Model& m, Data& d);

/// Copies the chain's vertebra angles and rates into the sample vectors d.chain_w / d.chain_v.
void refresh_chain_samples(const Model& m, Data& d);

/// Redesigns the current phase's controller with `c` (the phase's spec with a changed target) at the current state,
/// as begin_phase designs it: on success the law, its record (d.designs.back()) and a continuous law's feedback are
/// replaced, the limits and last command kept; on failure nothing changes and `why` says why. Allocates.
bool redesign_phase(const Model& m, Data& d, const ControllerSpec& c, std::string& why);

}  // namespace tentacle::internal
