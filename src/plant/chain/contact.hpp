#pragma once
// Velocity-level unilateral contact with Coulomb friction between the vertebrae and the world objects, solved
// inside chain_step's fixed-point iteration (docs/contact.md; the scheme):
//   per substep, at the start configuration q0: the candidates (pairs with gap < margin), their frames (normal n,
//   tangents) and Jacobian rows J (contact-point velocity along each direction = J v);
//   per iteration: the contact impulses P of the previous iteration enter the joint torques as J^T P / h, ABA
//   solves, then projected Gauss-Seidel on the friction cone corrects P with the Delassus operator
//   W = J (M + A)^-1 J^T (columns by aba_resolve on the factorisation of the first iteration, stuck friction-lock
//   DOFs held) so that the end-of-substep velocities satisfy
//       0 <= P_n  _|_  J_n v+ - b >= 0,   b = -g / h (g >= 0: never cross the surface within the substep),
//                                          b = -drift_rate g / h (g < 0: push a penetration out),
//       |P_t| <= mu P_n, and J_t v+ = 0 while inside the cone (exact stick), else P_t opposes the slip.
//   The fixed point (x from ABA with J^T P / h, P from the solve at that x) is exact; W frozen in a substep only
//   changes how fast it is reached.
#include "aba.hpp"
#include "tentacle/plant/chain/chain_data.hpp"

namespace tentacle::chain_internal {

/// Candidates, frames, J rows, targets and warm-start impulses at the kinematics in w (the start of the substep).
void contact_prepare(const ChainModel& m, ChainData& d, double h);
/// w.tau += J^T P_applied / h.
void contact_add_forces(const ChainModel& m, ChainData::Work& w, double h);
/// PGS from the current ABA solution x (accelerations) and stick torques lambda; updates x, lambda and P_applied.
void contact_solve(const ChainModel& m, ChainData& d, double h);
/// After an accepted substep: warm start and the outputs (ChainData::contacts, stats).
void contact_accept(const ChainModel& m, ChainData& d, double h);

/// Z = (M + A)^-1 J^T, LZ (stuck DOFs' holding torques) and W = J Z, on the factorisation aba_solve left.
template <class S>
void contact_delassus(const ChainModel& m, ChainData::Work& w) {
  const int rows = w.n_contacts * m.contact_rows;
  for (int r = 0; r < rows; ++r)
    aba_resolve<S>(m, w, w.c_J.col(r), w.mode, w.c_Z.col(r), w.c_LZ.col(r));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j <= i; ++j) w.c_W(i, j) = w.c_W(j, i) = w.c_J.col(i).dot(w.c_Z.col(j));
  w.delassus_ready = true;
}

}  // namespace tentacle::chain_internal
