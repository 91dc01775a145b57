#pragma once
// Internal to src/plant: the gravity term h(w) of (3.1) for given angle arrays (the step's explicit part).
#include <Eigen/Core>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {

// h at every node for the arrays given, without touching a DistributedData. Planar models write ht only
// (h_q = 0: callers keep hq zero). No allocation.
void gravity_into(const DistributedModel& m, const Eigen::VectorXd& wt, const Eigen::VectorXd& wq, Eigen::VectorXd& ht,
                  Eigen::VectorXd& hq);

}  // namespace tentacle
