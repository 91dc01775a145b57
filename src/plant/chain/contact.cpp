// Contact between the vertebrae and the world objects: candidates, Jacobians, projected Gauss-Seidel (contact.hpp).
#include "contact.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace tentacle::chain_internal {

namespace {
Eigen::Vector3d any_perpendicular(const Eigen::Vector3d& n) {
  const Eigen::Vector3d e = std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return n.cross(e).normalized();
}
}  // namespace

void contact_prepare(const ChainModel& m, ChainData& d, double h) {
  auto& w = d.work;
  w.n_contacts = 0;
  w.delassus_ready = false;
  w.pgs_capped = false;
  if (m.n_objects == 0) return;
  const auto& cs = m.geometry.contact;
  const int n = m.dofs_per_joint, nr = m.contact_rows;
  for (int i = 0; i < m.n_links; ++i) {
    const int k = i * n + n - 1;
    const Eigen::Vector3d a = w.p[i * n], b = a + w.R[k].col(2) * m.spacing;
    for (int o = 0; o < m.n_objects; ++o) {
      const int pair = i * m.n_objects + o;
      const ContactGeometry g = capsule_contact(m.objects_base[o], a, b, m.contact_radius[i]);
      if (!(g.gap < cs.margin)) continue;
      const int c = w.n_contacts++;
      w.c_pair[c] = pair;
      w.c_body[c] = k;
      w.c_mu[c] = m.objects_base[o].friction;
      w.c_gap[c] = g.gap;
      w.c_point[c] = g.point;
      w.c_bias[c] = g.gap >= 0.0 ? -g.gap / h : -cs.drift_rate * g.gap / h;
      d.stats.max_penetration = std::max(d.stats.max_penetration, -g.gap);
      Eigen::Vector3d* dir = &w.c_dir[c * nr];
      dir[0] = g.normal;
      if (nr == 2) {
        const Eigen::Vector3d t = Eigen::Vector3d::UnitY().cross(g.normal);
        dir[1] = t.norm() > 1e-9 ? Eigen::Vector3d(t.normalized()) : Eigen::Vector3d::UnitX();
      } else {
        dir[1] = any_perpendicular(g.normal);
        dir[2] = g.normal.cross(dir[1]);
      }
      // J row for direction e: d(e . c)/dq_j = e . (a_j x (c - p_j)), a_j the DOF axis in base coordinates
      for (int r = 0; r < nr; ++r) w.c_J.col(c * nr + r).setZero();
      for (int j = 0; j <= k; ++j) {
        const Eigen::Vector3d lever = (w.R[j] * axis_vector(m.dof_axis[j])).cross(g.point - w.p[j]);
        for (int r = 0; r < nr; ++r) w.c_J(j, c * nr + r) = dir[r].dot(lever);
      }
      for (int r = 0; r < nr; ++r) w.c_applied(c * nr + r) = w.c_P(c * nr + r) = h * w.pair_force[pair].dot(dir[r]);
      if (w.c_applied(c * nr) < 0.0) {  // a stale warm start never pulls
        for (int r = 0; r < nr; ++r) w.c_applied(c * nr + r) = w.c_P(c * nr + r) = 0.0;
      }
    }
  }
}

void contact_add_forces(const ChainModel& m, ChainData::Work& w, double h) {
  const int nr = m.contact_rows;
  for (int c = 0; c < w.n_contacts; ++c)
    for (int r = 0; r < nr; ++r) {
      const int col = c * nr + r;
      if (w.c_applied(col) != 0.0) w.tau.head(w.c_body[c] + 1).noalias() += (w.c_applied(col) / h) * w.c_J.col(col).head(w.c_body[c] + 1);
    }
}

void contact_solve(const ChainModel& m, ChainData& d, double h) {
  auto& w = d.work;
  const int nr = m.contact_rows, rows = w.n_contacts * nr;
  const auto& cs = m.geometry.contact;
  // contact velocities at the end of the substep with the impulses already in tau
  for (int r = 0; r < rows; ++r) {
    const int len = w.c_body[r / nr] + 1;
    w.c_u(r) = w.c_J.col(r).head(len).dot(w.v0.head(len)) + h * w.c_J.col(r).head(len).dot(w.x.head(len));
  }
  auto apply = [&](int col, double dp) {
    if (dp == 0.0) return;
    w.c_P(col) += dp;
    w.c_u.head(rows).noalias() += dp * w.c_W.col(col).head(rows);
  };
  bool converged = false;
  for (int sweep = 0; sweep < cs.max_iterations && !converged; ++sweep) {
    ++d.stats.contact_sweeps;
    double change = 0.0;
    for (int c = 0; c < w.n_contacts; ++c) {
      const int b = c * nr;
      const double wnn = w.c_W(b, b);
      if (!(wnn > 0.0)) continue;  // the contact cannot move (every DOF under it stuck): nothing to push
      const double pn = std::max(0.0, w.c_P(b) - (w.c_u(b) - w.c_bias[c]) / wnn);
      change = std::max(change, wnn * std::abs(pn - w.c_P(b)));
      apply(b, pn - w.c_P(b));
      const double bound = w.c_mu[c] * w.c_P(b);
      if (nr == 2) {
        const double wtt = w.c_W(b + 1, b + 1);
        double pt = wtt > 0.0 ? w.c_P(b + 1) - w.c_u(b + 1) / wtt : 0.0;
        pt = std::clamp(pt, -bound, bound);
        change = std::max(change, wtt * std::abs(pt - w.c_P(b + 1)));
        apply(b + 1, pt - w.c_P(b + 1));
      } else {
        const Eigen::Matrix2d wt = w.c_W.block<2, 2>(b + 1, b + 1);
        const Eigen::Vector2d ut(w.c_u(b + 1), w.c_u(b + 2)), p0(w.c_P(b + 1), w.c_P(b + 2));
        Eigen::Vector2d pt = wt.determinant() > 0.0 ? Eigen::Vector2d(p0 - wt.inverse() * ut) : Eigen::Vector2d::Zero();
        const double len = pt.norm();
        if (len > bound) pt *= len > 0.0 ? bound / len : 0.0;
        change = std::max(change, (wt * (pt - p0)).cwiseAbs().maxCoeff());
        apply(b + 1, pt(0) - p0(0));
        apply(b + 2, pt(1) - p0(1));
      }
    }
    converged = change <= cs.tolerance;
  }
  w.pgs_capped = !converged;
  for (int r = 0; r < rows; ++r) {
    const double dp = w.c_P(r) - w.c_applied(r);
    if (dp == 0.0) continue;
    w.x.noalias() += (dp / h) * w.c_Z.col(r);
    w.lambda.noalias() += (dp / h) * w.c_LZ.col(r);
    w.c_applied(r) = w.c_P(r);
  }
}

void contact_accept(const ChainModel& m, ChainData& d, double h) {
  if (m.n_objects == 0) return;
  auto& w = d.work;
  const int nr = m.contact_rows;
  const Eigen::Matrix3d& rb = m.geometry.base_rotation;
  const Eigen::Vector3d& pb = m.geometry.base_position;
  for (std::size_t p = 0; p < d.contacts.size(); ++p) {
    d.contacts[p] = ContactSample{};
    d.contacts[p].gap = m.geometry.contact.margin + 1.0;
    w.pair_force[p].setZero();
  }
  d.stats.contacts = 0;
  for (int c = 0; c < w.n_contacts; ++c) {
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), ft = Eigen::Vector3d::Zero();
    for (int r = 0; r < nr; ++r) f += (w.c_P(c * nr + r) / h) * w.c_dir[c * nr + r];
    for (int r = 1; r < nr; ++r) ft += (w.c_P(c * nr + r) / h) * w.c_dir[c * nr + r];
    const int pair = w.c_pair[c];
    w.pair_force[pair] = f;
    ContactSample& s = d.contacts[pair];
    s.gap = w.c_gap[c];
    s.normal = w.c_P(c * nr) / h;
    s.tangential = ft.norm();
    s.force = rb * f;
    s.point = pb + rb * w.c_point[c];
    if (s.normal > 0.0) ++d.stats.contacts;
  }
  if (w.pgs_capped && w.n_contacts > 0) ++d.stats.contact_unconverged;
}

}  // namespace tentacle::chain_internal
