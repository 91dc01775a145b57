#pragma once
// Internal to src/plant: the gravity term h(w) of (3.1) for given angle arrays (the step's explicit part).
#include <Eigen/Core>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {

// h at every node for the arrays given, without touching a DistributedData. Planar models write ht only
// (h_q = 0: callers keep hq zero). With the physical model and a locked distal suffix in `layout`, the weight of
// the rigid suffix acts on the last free node as the generalised force Q_ch = -dV/d(shift of channel ch over
// the suffix) = -rho_b g int_{s_L}^{l} (dz(s)/d shift) ds (planar: -rho_b g int (x(s) - x(s_L)) ds), added
// to h there as 2 Q / ds, i.e. as a torque at the free end (where the couple tau passes). `tip_force` (base
// coordinates, N; DistributedData::tip_force) is a point force at s = l added to every node's load resultant (the
// resultant beyond node i of a force at the tip), as a constant tip load is. No allocation.
void gravity_into(const DistributedModel& m, int layout, const Eigen::Vector3d& tip_force, const Eigen::VectorXd& wt,
                  const Eigen::VectorXd& wq, Eigen::VectorXd& ht, Eigen::VectorXd& hq);

}  // namespace tentacle
