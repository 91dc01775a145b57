#pragma once
/// \file distributed_statics.hpp
/// Static equilibria of the discrete distributed plant: the same operator as the dynamics with
/// w_t = w_tt = 0, i.e. EI w_ss + sigma_C c (w - w_r) + h(w) = 0 on the free nodes, the frozen nodes and the
/// base as boundary values, and EI w_s = tau at the free end. Gravity is handled by fixed-point iteration
/// (it is small for the paper's h). Used for the desired state of Theorem 1 (spec §6.1) and for tests.

#include <array>
#include <string>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {

struct StaticResult {
  bool ok = false;
  int iterations = 0;
  double residual = 0.0;  ///< max |change| of the last fixed-point iteration, rad
  std::string message;    ///< why it failed
};

/// Solves for the free nodes of layout `layout` under tip torque tau; w holds the boundary (frozen) values
/// on entry and the equilibrium on exit (locked suffix nodes follow rigidly, as in the dynamics).
StaticResult solve_static(const DistributedModel& m, int layout, const Channels& tau, std::array<Eigen::VectorXd, 2>& w,
                          int max_iterations = 200, double tolerance = 1e-13);

}  // namespace tentacle
