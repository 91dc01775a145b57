#pragma once
// Independent reference mechanics for the chain tests: forward kinematics written from the joint
// convention of chain_model.hpp with Eigen::AngleAxis, the mass matrix from body Jacobians, and the
// Lagrange equations with finite-difference derivatives (no recursive algorithm, no library code).
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <vector>

#include "tentacle/plant/chain/chain_model.hpp"

namespace chain_ref {

struct Ref {
  int links = 0, dpj = 1;
  double d = 0, mass = 0, tip_mass = 0;
  Eigen::Vector3d inertia;  // principal central moments (x, y, z)
  Eigen::Matrix3d RB;
  Eigen::Vector3d pB, g;
};

inline Ref from(const tentacle::ChainModel& m) {
  Ref r;
  r.links = m.n_links;
  r.dpj = m.dofs_per_joint;
  r.d = m.geometry.length / m.spec.links;
  r.mass = m.spec.linear_density * r.d;
  r.tip_mass = m.spec.tip_mass;
  const double lb = r.d - m.gap, rv = m.spec.vertebra_radius;
  r.inertia = Eigen::Vector3d(r.mass * (3 * rv * rv + lb * lb) / 12, r.mass * (3 * rv * rv + lb * lb) / 12, r.mass * rv * rv / 2);
  r.RB = m.geometry.base_rotation;
  r.pB = m.geometry.base_position;
  r.g = m.geometry.gravity;
  return r;
}

inline Eigen::Vector3d axis_of(int i) {
  return i == 0 ? Eigen::Vector3d(0, -1, 0) : (i == 1 ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 0, 1));
}

struct Kin {
  std::vector<Eigen::Matrix3d> R;    // world rotation of each vertebra
  std::vector<Eigen::Vector3d> com;  // world COM of each vertebra
  std::vector<Eigen::Vector3d> w;    // world axis of each DOF
  std::vector<Eigen::Vector3d> o;    // world point on each DOF axis (its joint centre)
  Eigen::Vector3d tip;
};

inline Kin kinematics(const Ref& r, const Eigen::VectorXd& q) {
  Kin k;
  Eigen::Matrix3d R = r.RB;
  Eigen::Vector3d p = r.pB;
  for (int j = 0; j < r.links; ++j) {
    for (int i = 0; i < r.dpj; ++i) {
      const Eigen::Vector3d a = R * axis_of(i);
      k.w.push_back(a);
      k.o.push_back(p);
      R = R * Eigen::AngleAxisd(q(j * r.dpj + i), axis_of(i)).toRotationMatrix();
    }
    k.R.push_back(R);
    k.com.push_back(p + R.col(2) * (r.d / 2));
    p += R.col(2) * r.d;
  }
  k.tip = p;
  return k;
}

// COM linear and angular Jacobians of vertebra i (3 x n each).
inline void jacobians(const Ref& r, const Kin& k, int i, Eigen::MatrixXd& jv, Eigen::MatrixXd& jw, bool tip = false) {
  const int n = r.links * r.dpj;
  jv = Eigen::MatrixXd::Zero(3, n);
  jw = Eigen::MatrixXd::Zero(3, n);
  const Eigen::Vector3d p = tip ? k.tip : k.com[i];
  for (int c = 0; c < (i + 1) * r.dpj; ++c) {
    jv.col(c) = k.w[c].cross(p - k.o[c]);
    jw.col(c) = k.w[c];
  }
}

inline Eigen::MatrixXd mass_matrix(const Ref& r, const Eigen::VectorXd& q) {
  const int n = r.links * r.dpj;
  const Kin k = kinematics(r, q);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n), jv, jw;
  for (int i = 0; i < r.links; ++i) {
    jacobians(r, k, i, jv, jw);
    const Eigen::Matrix3d Iw = k.R[i] * r.inertia.asDiagonal() * k.R[i].transpose();
    M += r.mass * jv.transpose() * jv + jw.transpose() * Iw * jw;
  }
  jacobians(r, k, r.links - 1, jv, jw, true);
  M += r.tip_mass * jv.transpose() * jv;
  return M;
}

inline double potential(const Ref& r, const Eigen::VectorXd& q) {
  const Kin k = kinematics(r, q);
  double v = 0;
  for (int i = 0; i < r.links; ++i) v -= r.mass * r.g.dot(k.com[i] - r.pB);
  return v - r.tip_mass * r.g.dot(k.tip - r.pB);
}

inline Eigen::VectorXd gravity_force(const Ref& r, const Eigen::VectorXd& q) {
  const Kin k = kinematics(r, q);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(q.size());
  Eigen::MatrixXd jv, jw;
  for (int i = 0; i < r.links; ++i) {
    jacobians(r, k, i, jv, jw);
    f += r.mass * jv.transpose() * r.g;
  }
  jacobians(r, k, r.links - 1, jv, jw, true);
  return f + r.tip_mass * jv.transpose() * r.g;
}

// q_dd of  M q_dd + (dM/dt) v - dT/dq = Q_g + tau, derivatives by central differences.
inline Eigen::VectorXd accelerations(const Ref& r, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                     const Eigen::VectorXd& tau) {
  const double eps = 1e-6;
  const int n = static_cast<int>(q.size());
  const Eigen::MatrixXd M = mass_matrix(r, q);
  const Eigen::MatrixXd Mdot = (mass_matrix(r, q + eps * v) - mass_matrix(r, q - eps * v)) / (2 * eps);
  Eigen::VectorXd dTdq(n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e(i) = eps;
    dTdq(i) = 0.5 * v.dot((mass_matrix(r, q + e) - mass_matrix(r, q - e)) * v) / (2 * eps);
  }
  return M.ldlt().solve(tau + gravity_force(r, q) - Mdot * v + dTdq);
}

// Hessian of the gravity potential by central differences of the (analytic) gravity force.
inline Eigen::MatrixXd gravity_stiffness(const Ref& r, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  const double eps = 1e-6;
  Eigen::MatrixXd K(n, n);
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e(i) = eps;
    K.col(i) = -(gravity_force(r, q + e) - gravity_force(r, q - e)) / (2 * eps);
  }
  return 0.5 * (K + K.transpose());
}

}  // namespace chain_ref
