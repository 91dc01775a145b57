#pragma once
// Articulated-body algorithm over the chain's DOF frames (one revolute DOF per frame; the massless
// intermediate frames of 2- and 3-DOF joints need no special case), hybrid form: a DOF is either
// free (torque known, acceleration solved) or prescribed (acceleration known, torque returned).
// Featherstone (2008) Table 7.1 (ABA) and §9.2 (hybrid dynamics); "armature" adds to D_i = S^T I^A S.
// Cost O(n_dof) with fixed-size D x D blocks (D = 3 planar, 6 spatial).

#include <vector>

#include "spatial.hpp"
#include "tentacle/plant/chain/chain_data.hpp"
#include "tentacle/plant/chain/chain_model.hpp"

namespace tentacle::chain_internal {

template <class S>
struct AbaArrays {
  std::vector<typename S::Mat>& X;
  std::vector<typename S::Mat>& IA;
  std::vector<typename S::Vec>& v;
  std::vector<typename S::Vec>& c;
  std::vector<typename S::Vec>& pA;
  std::vector<typename S::Vec>& a;
  std::vector<typename S::Vec>& U;
  const std::vector<typename S::Mat>& I;
};

inline AbaArrays<Planar> arrays(const ChainModel& m, ChainData::Work& w, Planar) {
  return {w.Xp, w.IAp, w.vp, w.cp, w.pAp, w.ap, w.Up, m.inertia_planar};
}
inline AbaArrays<Spatial> arrays(const ChainModel& m, ChainData::Work& w, Spatial) {
  return {w.Xs, w.IAs, w.vs, w.cs, w.pAs, w.as, w.Us, m.inertia_spatial};
}

/// Offset along the parent's axis of DOF frame k (a joint's first DOF sits one spacing up).
inline double tree_offset(const ChainModel& m, int k) {
  return (k > 0 && k % m.dofs_per_joint == 0) ? m.spacing : 0.0;
}

/// Pass 1: transforms, velocities, velocity-product accelerations, poses (w.R, w.p, w.omega), and
/// the articulated quantities initialised to the rigid ones (IA = I, pA = v x* I v).
template <class S>
void aba_kinematics(const ChainModel& m, ChainData::Work& w, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  auto A = arrays(m, w, S{});
  for (int k = 0; k < m.n_dof; ++k) {
    const int axis = m.dof_axis[k];
    const double up = tree_offset(m, k);
    A.X[k] = S::joint_xform(axis, q(k), up);
    const typename S::Vec vj = S::motion_axis(axis) * qd(k);
    if (k == 0) {
      A.v[k] = vj;
      A.c[k].setZero();
      w.R[k] = axis_rotation(axis, q(k));
      w.p[k].setZero();
    } else {
      A.v[k] = A.X[k] * A.v[k - 1] + vj;
      A.c[k] = S::crm(A.v[k]) * vj;
      w.p[k] = w.p[k - 1] + w.R[k - 1].col(2) * up;
      w.R[k] = w.R[k - 1] * axis_rotation(axis, q(k));
    }
    w.omega[k] = S::omega3(A.v[k], w.R[k]);
    A.IA[k] = A.I[k];
    A.pA[k] = S::crf(A.v[k]) * (A.I[k] * A.v[k]);
  }
}

/// Adds the external tip couple (base coordinates, w.tip_couple), the external loads (constant world
/// forces on the vertebrae, ChainModel::load_force / load_lever), the live tip force (w.tip_force) and the
/// absolute drag to pA.
template <class S>
void aba_external(const ChainModel& m, ChainData::Work& w) {
  auto A = arrays(m, w, S{});
  const int last = m.n_dof - 1;
  A.pA[last] -= S::couple(w.tip_couple, w.R[last]);
  if (!m.load_force.empty())
    for (int i = 0; i < m.n_links; ++i) {
      const int k = i * m.dofs_per_joint + m.dofs_per_joint - 1;  // the vertebra's body frame
      A.pA[k] -= S::load(m.load_force[i], m.load_lever[i], w.R[k]);
    }
  if (w.tip_force.squaredNorm() > 0.0) {  // a live tip push (ChainInput::tip_force): a point load at s = l
    const int i = m.n_links - 1;
    A.pA[last] -= S::load(w.tip_force, (m.geometry.length - m.s_start[i]) * w.tip_force, w.R[last]);
  }
  const double c = m.spec.drag * m.spacing;
  if (c > 0.0)
    for (int k = m.dofs_per_joint - 1; k < m.n_dof; k += m.dofs_per_joint) A.pA[k] -= S::angular_drag(A.v[k], c);
}

/// Passes 2 and 3. Free DOFs (mode 0) get x = q_dd from torque tau; prescribed DOFs (mode 1) keep
/// x(k) and get lambda(k) = the extra torque needed on top of tau. Gravity enters as the base
/// acceleration -g.
template <class S>
void aba_solve(const ChainModel& m, ChainData::Work& w, const Eigen::VectorXd& tau, const Eigen::VectorXd& armature,
               const std::vector<std::uint8_t>& mode, Eigen::VectorXd& x, Eigen::VectorXd& lambda) {
  auto A = arrays(m, w, S{});
  for (int k = m.n_dof - 1; k >= 0; --k) {
    const typename S::Vec s = S::motion_axis(m.dof_axis[k]);
    typename S::Mat ia;
    typename S::Vec pa;
    if (mode[k] == 0) {
      A.U[k] = A.IA[k] * s;
      w.Dinv[k] = 1.0 / (s.dot(A.U[k]) + armature(k));
      w.u[k] = tau(k) - s.dot(A.pA[k]);
      if (k == 0) continue;
      ia = A.IA[k] - w.Dinv[k] * A.U[k] * A.U[k].transpose();
      pa = A.pA[k] + ia * A.c[k] + A.U[k] * (w.Dinv[k] * w.u[k]);
    } else {
      if (k == 0) continue;
      ia = A.IA[k];
      pa = A.pA[k] + ia * (A.c[k] + s * x(k));
    }
    A.IA[k - 1].noalias() += A.X[k].transpose() * ia * A.X[k];
    A.pA[k - 1].noalias() += A.X[k].transpose() * pa;
  }
  const typename S::Vec a0 = S::gravity_accel(m.gravity_base);
  for (int k = 0; k < m.n_dof; ++k) {
    const typename S::Vec s = S::motion_axis(m.dof_axis[k]);
    const typename S::Vec ap = A.X[k] * (k == 0 ? a0 : A.a[k - 1]) + A.c[k];
    if (mode[k] == 0) {
      x(k) = w.Dinv[k] * (w.u[k] - A.U[k].dot(ap));
      A.a[k] = ap + s * x(k);
    } else {
      A.a[k] = ap + s * x(k);
      lambda(k) = s.dot(A.IA[k] * A.a[k] + A.pA[k]) + armature(k) * x(k) - tau(k);
    }
  }
}

/// A second right-hand side through the factorisation left by aba_solve (same q, armature, modes):
/// x = (M + A)^-1 tau with no velocity products, no gravity, prescribed DOFs held at x = 0; lambda
/// gets their holding torques. Reuses the articulated inertias, U and D; overwrites pA and a.
template <class S>
void aba_resolve(const ChainModel& m, ChainData::Work& w, const Eigen::Ref<const Eigen::VectorXd>& tau,
                 const std::vector<std::uint8_t>& mode, Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::VectorXd> lambda) {
  auto A = arrays(m, w, S{});
  for (int k = 0; k < m.n_dof; ++k) A.pA[k].setZero();
  for (int k = m.n_dof - 1; k >= 0; --k) {
    const typename S::Vec s = S::motion_axis(m.dof_axis[k]);
    typename S::Vec pa = A.pA[k];
    if (mode[k] == 0) {
      w.u[k] = tau(k) - s.dot(A.pA[k]);
      pa += A.U[k] * (w.Dinv[k] * w.u[k]);
    }
    if (k > 0) A.pA[k - 1].noalias() += A.X[k].transpose() * pa;
  }
  for (int k = 0; k < m.n_dof; ++k) {
    const typename S::Vec s = S::motion_axis(m.dof_axis[k]);
    const typename S::Vec ap = k == 0 ? S::Vec::Zero().eval() : (A.X[k] * A.a[k - 1]).eval();
    if (mode[k] == 0) {
      x(k) = w.Dinv[k] * (w.u[k] - A.U[k].dot(ap));
      A.a[k] = ap + s * x(k);
    } else {
      x(k) = 0.0;
      A.a[k] = ap;
      lambda(k) = s.dot(A.IA[k] * A.a[k] + A.pA[k]) - tau(k);
    }
  }
}

}  // namespace tentacle::chain_internal
