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
/// C = tau_theta e_q - tau_q e_theta of the tip tangent (world), i.e. tau_theta about the axis that
/// turns the tangent towards +theta, tau_q about the axis that turns it towards +q. 2-D: about -Y.
Eigen::Vector3d tip_couple_base(const ChainModel& m, const ChainData::Work& w, const std::array<double, 2>& tau);

/// Recomputes kinematics at (data.q, data.v) and fills every output. unwrap_in_time: theta of each
/// vertebra is unwrapped against its previous output (else along the chain from the base).
void update_outputs(const ChainModel& m, ChainData& d, bool unwrap_in_time);

}  // namespace tentacle::chain_internal
