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
/// World: the objects with contact = true become ContactObjects (names aside; their vectors must have 3 components and
/// a non-zero normal / axis, else std::invalid_argument), with world.contact's solver settings and arm radius.
ChainGeometry chain_geometry(const PlantSpec& plant, const std::vector<LoadSpec>& loads = {}, const WorldSpec* world = nullptr);

/// True when chain_geometry() may convert world.objects (every vector of 3 finite-or-not components, normals and axes
/// non-zero); the scenario validation reports the problems.
bool world_objects_convertible(const WorldSpec& world);

/// The chain's parameters with the fields the scenario keeps once for both plants filled in:
/// links = plant.vertebrae, linear_density = plant.rho_b.
ChainSpec chain_spec(const PlantSpec& plant);

/// The pressure command of every segment for a phase: `pressure` when given, else the chain's
/// max_pressure on the locked segments and 0 elsewhere, Pa.
std::vector<double> phase_pressures(const PlantSpec& plant, const PhaseSpec& phase);

}  // namespace tentacle
