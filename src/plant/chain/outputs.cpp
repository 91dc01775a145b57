// Outputs (vertebra angles per (2.2), joint positions, films), state setting, data blocks.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "internal.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

namespace tentacle {
namespace ci = chain_internal;

namespace {

constexpr double kPi = std::numbers::pi;

// theta of a tangent in the (2.2) chart, unwrapped to within pi of ref.
double unwrap(double raw, double ref) { return ref + std::remainder(raw - ref, 2.0 * kPi); }

double base_theta(const ChainModel& m) {
  const Eigen::Vector3d t = m.geometry.base_rotation.col(2);
  return std::hypot(t.x(), t.z()) < 1e-12 ? kPi / 2 : std::atan2(t.z(), t.x());
}

void check_size(const char* what, Eigen::Index got, int expected) {
  if (got != expected)
    throw std::invalid_argument(std::string(what) + ": expected size " + std::to_string(expected) + ", got " + std::to_string(got));
}

}  // namespace

namespace chain_internal {

Eigen::Vector3d tip_couple_base(const ChainModel& m, const ChainData::Work& w, const std::array<double, 2>& tau) {
  // About the tip vertebra's own bending axes: -Y (theta), +X (q).
  return w.R[m.n_dof - 1] * Eigen::Vector3d(tau[1], -tau[0], 0.0);
}

void update_outputs(const ChainModel& m, ChainData& d, bool unwrap_in_time) {
  auto& w = d.work;
  with_space(m, [&](auto s) { aba_kinematics<decltype(s)>(m, w, d.q, d.v); });
  const Eigen::Matrix3d& rb = m.geometry.base_rotation;
  const Eigen::Vector3d& pb = m.geometry.base_position;
  const int n = m.dofs_per_joint;
  d.stats.singular = false;
  d.stats.face_contact = 0;
  double theta_prev = base_theta(m), theta_sum = theta_prev, rate_sum = 0.0;
  for (int i = 0; i < m.n_links; ++i) {
    const int k = i * n + n - 1;  // the vertebra's body frame
    VertebraSample& vs = d.vertebrae[i];
    vs.s_start = m.s_start[i];
    vs.s_end = m.s_end[i];
    d.joint_positions[i] = pb + rb * w.p[i * n];
    const double c = i == 0 ? w.R[k](2, 2) : w.R[k].col(2).dot(w.R[k - n].col(2));
    if (std::acos(std::clamp(c, -1.0, 1.0)) >= m.contact_angle) ++d.stats.face_contact;
    if (m.dimension == 2) {
      theta_sum += d.q(k);
      rate_sum += d.v(k);
      vs.theta = theta_sum;
      vs.theta_dot = rate_sum;
      vs.q = kPi / 2;
      vs.q_dot = 0.0;
      continue;
    }
    const Eigen::Vector3d t = rb * w.R[k].col(2);
    const Eigen::Vector3d td = (rb * w.omega[k]).cross(t);
    const double sq = std::hypot(t.x(), t.z());
    vs.q = std::acos(std::clamp(t.y(), -1.0, 1.0));
    if (sq < 1e-9) {
      d.stats.singular = true;
      vs.theta = unwrap_in_time ? vs.theta : theta_prev;
      vs.theta_dot = 0.0;
      vs.q_dot = 0.0;
    } else {
      vs.theta = unwrap(std::atan2(t.z(), t.x()), unwrap_in_time ? vs.theta : theta_prev);
      vs.theta_dot = (t.x() * td.z() - t.z() * td.x()) / (sq * sq);
      vs.q_dot = -td.y() / sq;
    }
    theta_prev = vs.theta;
  }
  const int last = m.n_dof - 1;
  d.joint_positions[m.n_links] = pb + rb * (w.p[last] + w.R[last].col(2) * m.spacing);
  for (int k = 0; k < m.n_segments; ++k) {
    const double kappa = (d.vertebrae[m.film_upper[k]].theta - d.vertebrae[m.film_lower[k]].theta) / m.film_length;
    d.films[k] = read_thick_film(m.spec.film, kappa);
  }
}

}  // namespace chain_internal

ChainInput make_chain_input(const ChainModel& m) {
  ChainInput u;
  u.pressure.assign(m.n_segments, 0.0);
  return u;
}

ChainData make_chain_data(const ChainModel& m) {
  ChainData d;
  const int n = m.n_dof;
  d.q = Eigen::VectorXd::Zero(n);
  d.v = Eigen::VectorXd::Zero(n);
  d.pressure.assign(m.n_segments, 0.0);
  d.stick.assign(n, 0);
  d.vertebrae.resize(m.n_links);
  d.joint_positions.resize(m.n_links + 1);
  d.films.resize(m.n_segments);
  d.cable_tension.assign(m.n_cables, 0.0);
  auto& w = d.work;
  for (Eigen::VectorXd* x : {&w.q0, &w.v0, &w.dv, &w.dv_new, &w.x, &w.q_th, &w.v_th, &w.tau, &w.armature, &w.lambda,
                             &w.friction_static, &w.friction_kinetic, &w.sign, &w.warm})
    *x = Eigen::VectorXd::Zero(n);
  w.cable_jacobian = Eigen::MatrixXd::Zero(n, m.n_cables);
  for (Eigen::MatrixXd* x : {&w.motor_j, &w.motor_g, &w.motor_z, &w.motor_lz}) *x = Eigen::MatrixXd::Zero(n, 2);
  w.mode.assign(n, 0);
  w.pressure0.assign(m.n_segments, 0.0);
  w.stick0.assign(n, 0);
  w.flips.assign(n, 0);
  if (m.dimension == 2) {
    w.Xp.resize(n), w.IAp.resize(n), w.vp.resize(n), w.cp.resize(n), w.pAp.resize(n), w.ap.resize(n), w.Up.resize(n);
  } else {
    w.Xs.resize(n), w.IAs.resize(n), w.vs.resize(n), w.cs.resize(n), w.pAs.resize(n), w.as.resize(n), w.Us.resize(n);
  }
  w.Dinv.assign(n, 0.0);
  w.u.assign(n, 0.0);
  w.R.assign(n, Eigen::Matrix3d::Identity());
  w.p.assign(n, Eigen::Vector3d::Zero());
  w.omega.assign(n, Eigen::Vector3d::Zero());
  // contact: every (vertebra, object) pair may be a candidate at once
  const int pairs = m.n_links * m.n_objects, rows = pairs * m.contact_rows;
  d.contacts.assign(pairs, ContactSample{});
  for (auto& c : d.contacts) c.gap = m.geometry.contact.margin + 1.0;
  w.c_pair.assign(pairs, 0), w.c_body.assign(pairs, 0);
  w.c_mu.assign(pairs, 0.0), w.c_bias.assign(pairs, 0.0), w.c_gap.assign(pairs, 0.0);
  w.c_dir.assign(rows, Eigen::Vector3d::Zero());
  w.c_point.assign(pairs, Eigen::Vector3d::Zero());
  w.c_J = Eigen::MatrixXd::Zero(n, rows);
  w.c_Z = Eigen::MatrixXd::Zero(n, rows);
  w.c_LZ = Eigen::MatrixXd::Zero(n, rows);
  w.c_W = Eigen::MatrixXd::Zero(rows, rows);
  for (Eigen::VectorXd* x : {&w.c_P, &w.c_applied, &w.c_u, &w.c_dP}) *x = Eigen::VectorXd::Zero(rows);
  w.pair_force.assign(pairs, Eigen::Vector3d::Zero());
  ci::update_outputs(m, d, false);
  return d;
}

void chain_set_state(const ChainModel& m, ChainData& d, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  check_size("chain_set_state q", q.size(), m.n_dof);
  check_size("chain_set_state v", v.size(), m.n_dof);
  d.q = q;
  d.v = v;
  std::fill(d.stick.begin(), d.stick.end(), 0);
  std::fill(d.work.pair_force.begin(), d.work.pair_force.end(), Eigen::Vector3d::Zero());
  d.work.warm.setZero();
  ci::update_outputs(m, d, false);
}

Eigen::VectorXd chain_configuration_from_angles(const ChainModel& m, const std::vector<double>& theta,
                                                const std::vector<double>& q) {
  check_size("chain_configuration_from_angles theta", static_cast<Eigen::Index>(theta.size()), m.n_links);
  if (m.dimension == 3) check_size("chain_configuration_from_angles q", static_cast<Eigen::Index>(q.size()), m.n_links);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(m.n_dof);
  if (m.dimension == 2) {
    double prev = base_theta(m);
    for (int i = 0; i < m.n_links; ++i) out(i) = theta[i] - prev, prev = theta[i];
    return out;
  }
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();  // base_R_vertebra
  const int n = m.dofs_per_joint;
  for (int i = 0; i < m.n_links; ++i) {
    const Eigen::Vector3d t_world(std::cos(theta[i]) * std::sin(q[i]), std::cos(q[i]), std::sin(theta[i]) * std::sin(q[i]));
    const Eigen::Vector3d t = r.transpose() * (m.geometry.base_rotation.transpose() * t_world);
    // R_-y(a) R_x(b) z = (-cos b sin a, -sin b, cos b cos a)
    const double b = -std::asin(std::clamp(t.y(), -1.0, 1.0)), a = std::atan2(-t.x(), t.z());
    out(i * n) = a;
    out(i * n + 1) = b;
    r = r * ci::axis_rotation(0, a) * ci::axis_rotation(1, b);
  }
  return out;
}

}  // namespace tentacle
