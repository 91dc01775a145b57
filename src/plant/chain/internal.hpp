#pragma once
// Shared pieces of the chain implementation files.
#include <array>

#include "aba.hpp"
#include "tentacle/plant/chain/chain_data.hpp"

namespace tentacle::chain_internal {

/// Calls f(Planar{}) or f(Spatial{}) by the model's dimension.
template <class F>
decltype(auto) with_space(const ChainModel& m, F&& f) {
  if (m.dimension == 2) return f(Planar{});
  return f(Spatial{});
}

/// The ideal tip couple for channel torques tau (base coordinates), from the tip pose in w.R:
/// tau_theta about the tip vertebra's -Y axis, tau_q about its +X axis (the axes that turn its
/// tangent towards +theta / +q at the rest pose, exactly e_q and -e_theta of (2.2) in the planar
/// case). A couple built from the (2.2) chart instead would be singular at sin q = 0.
Eigen::Vector3d tip_couple_base(const ChainModel& m, const ChainData::Work& w, const std::array<double, 2>& tau);

/// Recomputes kinematics at (data.q, data.v) and fills every output. unwrap_in_time: theta of each
/// vertebra is unwrapped against its previous output (else along the chain from the base).
void update_outputs(const ChainModel& m, ChainData& d, bool unwrap_in_time);

}  // namespace tentacle::chain_internal
