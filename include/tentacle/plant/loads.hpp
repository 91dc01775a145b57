#pragma once
/// \file loads.hpp
/// External loads on the arm, constant in time, in the world frame (docs/loads.md): point forces at an
/// arc length s and uniformly distributed forces per length on [s_begin, s_end]. Both plants take them:
/// the chain as wrenches on its vertebrae (ChainGeometry::loads), the distributed plant as generalised
/// forces on the node angles (set_distributed_loads in distributed_plant.hpp's terms, below).

#include <Eigen/Core>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// A resolved load: the tip default filled in (LoadSpec::s < 0, s_end < 0 -> l).
struct ArmLoad {
  bool distributed = false;
  double s_begin = 0.0;       ///< m; a point load acts at s_begin (= s_end)
  double s_end = 0.0;         ///< m
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< world frame: N (point) or N/m (distributed)
};

/// The loads of a scenario with the tip defaults resolved against the arm length l. Force vectors
/// must have 3 components (validate() checks; a wrong size throws std::invalid_argument).
std::vector<ArmLoad> resolve_loads(const std::vector<LoadSpec>& loads, double length);

/// World_R_base from a rotation vector (3 components, rad): the plant.base_pose.rotation convention.
Eigen::Matrix3d rotation_from_vector(const std::vector<double>& rotation_vector);

struct DistributedModel;

/// Compiles the loads and the base pose into the distributed model (call once after
/// compile_distributed): the resultant R_i of every load beyond node i, in base coordinates (and, with
/// physical gravity and a rotated base, the weight rho_b g_base (l - s_i) with g_base = R_B^T (0, 0, -g)),
/// so that the explicit part of (3.1) gains h_ch(s_i) = R_i . dt/d omega_ch(s_i) (t of (2.2)). A point
/// load between nodes is shared by the two nodes around it as the trapezoid backbone r(s) moves it.
/// With the identity pose and no loads the model is left unchanged (the fast gravity path).
void set_distributed_loads(DistributedModel& model, const std::vector<ArmLoad>& loads);

}  // namespace tentacle
