#pragma once
/// \file chain_from_spec.hpp
/// The vertebra chain's geometry from a scenario's plant section: length, segments, dimension, gravity
/// (plant.g along plant.chain.gravity_direction; none when plant.gravity = off), base pose
/// (plant.base_pose.position, plant.base_pose.rotation as a rotation vector), and the scenario's loads.

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/plant/chain/chain_model.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// Problems of the pose vectors themselves (sizes 3, a non-zero gravity direction), named
/// plant.chain.gravity_direction, plant.base_pose.position, plant.base_pose.rotation. Empty when chain_geometry() may be called.
Diagnostics validate_chain_pose(const PlantSpec& plant);

/// The geometry; the pose vectors must be valid (validate_chain_pose), else std::invalid_argument.
/// Loads: the scenario's `loads` (force vectors of 3 components, else std::invalid_argument).
ChainGeometry chain_geometry(const PlantSpec& plant, const std::vector<LoadSpec>& loads = {});

/// The chain's parameters with the fields the scenario keeps once for both plants filled in:
/// links = plant.vertebrae, linear_density = plant.rho_b.
ChainSpec chain_spec(const PlantSpec& plant);

/// The pressure command of every segment for a phase: `pressure` when given, else the chain's
/// max_pressure on the locked segments and 0 elsewhere, Pa.
std::vector<double> phase_pressures(const PlantSpec& plant, const PhaseSpec& phase);

}  // namespace tentacle
