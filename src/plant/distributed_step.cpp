// Time stepping of the distributed plant: ARS(2,2,2) IMEX and explicit RK4 (see distributed_plant.hpp).
#include <cmath>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {

namespace {

const double kGamma = 1.0 - 1.0 / std::sqrt(2.0);
const double kDelta = 1.0 - 1.0 / (2.0 * kGamma);
constexpr double kRest = 1.5707963267948966;

// h(w) at every node for the arrays given (gravity_into mirrors compute_gravity without touching d.w).
void gravity_into(const DistributedModel& m, const Eigen::VectorXd& wt, const Eigen::VectorXd& wq,
                  Eigen::VectorXd& ht, Eigen::VectorXd& hq) {
  const auto& p = m.spec;
  const int n = m.n_nodes;
  const bool planar = m.n_channels == 1;
  if (p.gravity == GravityModel::kOff) {
    ht.setZero();
    hq.setZero();
    return;
  }
  if (p.gravity == GravityModel::kPaper) {
    const double k = p.rho_b * p.g * p.area;
    double acc_t = 0.0, acc_q = 0.0, prev_t = 0.0, prev_q = 0.0;
    for (int i = 0; i < n; ++i) {
      const double th = wt(i), q = planar ? kRest : wq(i);
      const double ft = std::cos(th) * std::sin(q), fq = std::sin(th) * std::cos(q);
      if (i > 0) {
        acc_t += 0.5 * m.ds * (prev_t + ft);
        acc_q += 0.5 * m.ds * (prev_q + fq);
      }
      prev_t = ft;
      prev_q = fq;
      ht(i) = k * acc_t;
      hq(i) = planar ? 0.0 : k * acc_q;
    }
    return;
  }
  const double k = p.rho_b * p.g;
  for (int i = 0; i < n; ++i) {
    const double th = wt(i), q = planar ? kRest : wq(i);
    const double arm = p.length - m.s(i);
    ht(i) = -k * arm * std::cos(th) * std::sin(q);
    hq(i) = planar ? 0.0 : -k * arm * std::sin(th) * std::cos(q);
  }
}

double offset_at(const BoundaryTorque& u, int ch, double t) {
  return u.schedule != nullptr ? u.schedule->eval(ch, t - u.schedule_t0) : u.offset[ch];
}

// (A w)_k + constant terms on the free nodes: elasticity, C term, Dirichlet coupling, tip torque.
double linear_row(const ChannelOperator& op, const PlantLayout& lay, const Eigen::VectorXd& w, int k, double tau) {
  const int n = lay.n_free();
  const int i = lay.first_free + k;
  double r = op.a_diag(k) * w(i) + op.source;
  if (k > 0) r += op.a_lower(k) * w(i - 1);
  if (k + 1 < n) r += op.a_upper(k) * w(i + 1);
  if (k == 0 && !lay.neumann_left) r += op.left_coupling * w(i - 1);
  if (k == n - 1) r += op.tip_gain * tau;
  return r;
}

// Implicit stage of ARS222 for one channel: W = Rw + gd V, V = Rv + gd f_I(W, V), on the free nodes.
// Inputs d.rw / d.rv (all nodes; frozen nodes hold w and 0), output d.wk / d.vk. False if singular.
bool implicit_stage(const DistributedModel& m, DistributedData& d, int ch, double ts, const BoundaryTorque& u) {
  const PlantLayout& lay = m.layouts[d.layout];
  const ChannelOperator& op = m.ops[d.layout][ch];
  const int n = lay.n_free(), f = lay.first_free;
  const double gd = kGamma * m.dt;
  const Eigen::VectorXd& rw = d.rw[ch];
  const Eigen::VectorXd& rv = d.rv[ch];
  double tau_known = offset_at(u, ch, ts);
  if (u.a[ch] != nullptr) tau_known += u.a[ch]->dot(rw);
  auto z = d.vk[ch].segment(f, n);
  for (int k = 0; k < n; ++k) z(k) = rv(f + k) + gd * linear_row(op, lay, rw, k, tau_known);
  op.stage.solve_in_place(z);
  if (u.a[ch] != nullptr || u.b[ch] != nullptr) {
    const double denom = 1.0 - d.fb_cu[ch];
    if (denom == 0.0 || !std::isfinite(denom)) return false;
    const double cz = d.fb_c[ch].head(n).dot(z);
    z += op.stage_u * (cz / denom);
  }
  d.wk[ch] = rw;
  d.wk[ch].segment(f, n) += gd * z;
  for (int i = 0; i < m.n_nodes; ++i)
    if (i < f || i >= f + n) d.vk[ch](i) = 0.0;
  return true;
}

// rigid locked suffix follows the last free node; torque at the end of the step; guards
PlantStatus finish_step(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u) {
  const PlantLayout& lay = m.layouts[d.layout];
  d.t += m.dt;
  PlantStatus st = PlantStatus::kOk;
  for (int ch = 0; ch < m.n_channels; ++ch) {
    if (!lay.all_locked) {
      const int L = lay.last_free;
      for (int i = L + 1; i < m.n_nodes; ++i) {
        d.w[ch](i) = d.w[ch](L) + d.lock_ref[ch](i) - d.lock_ref[ch](L);
        d.v[ch](i) = d.v[ch](L);
      }
    }
    double tau = offset_at(u, ch, d.t);
    if (u.a[ch] != nullptr) tau += u.a[ch]->dot(d.w[ch]);
    if (u.b[ch] != nullptr) tau += u.b[ch]->dot(d.v[ch]);
    d.tau[ch] = tau;
    const double wmax = d.w[ch].cwiseAbs().maxCoeff(), vmax = d.v[ch].cwiseAbs().maxCoeff();
    if (!std::isfinite(wmax) || !std::isfinite(vmax) || !std::isfinite(tau)) return PlantStatus::kNonFinite;
    if (wmax > m.max_angle) st = PlantStatus::kDiverged;
  }
  return st;
}

PlantStatus step_ars222(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u) {
  const PlantLayout& lay = m.layouts[d.layout];
  const int nc = m.n_channels, n = lay.n_free(), f = lay.first_free;
  const double dt = m.dt, gd = kGamma * dt;
  // stage 1: explicit gravity at the start state
  for (int ch = 0; ch < nc; ++ch) {
    d.w0[ch] = d.w[ch];
    d.v0[ch] = d.v[ch];
  }
  gravity_into(m, d.w0[0], d.w0[1], d.g1[0], d.g1[1]);
  // stage 2: Y2 = y_n + dt g f_I(Y2) + dt g f_E(Y1)
  for (int ch = 0; ch < nc; ++ch) {
    const double inv = 1.0 / m.params[ch].I_rho;
    d.rw[ch] = d.w0[ch];
    d.rv[ch] = d.v0[ch];
    d.rv[ch].segment(f, n) += (gd * inv) * d.g1[ch].segment(f, n);
    if (!implicit_stage(m, d, ch, d.t + gd, u)) return PlantStatus::kNonFinite;
    // I2 = f_I(Y2) on v, recovered from the stage equation
    d.i2[ch].segment(f, n) = (d.vk[ch].segment(f, n) - d.rv[ch].segment(f, n)) / gd;
    d.w[ch] = d.wk[ch];  // W2 (temporarily in w for gravity)
    d.v[ch] = d.vk[ch];
  }
  gravity_into(m, d.w[0], d.w[1], d.g2[0], d.g2[1]);
  // stage 3: Y3 = y_n + dt((1-g) f_I(Y2) + g f_I(Y3) + delta f_E(Y1) + (1-delta) f_E(Y2)); y_{n+1} = Y3
  for (int ch = 0; ch < nc; ++ch) {
    const double inv = 1.0 / m.params[ch].I_rho;
    d.rw[ch] = d.w0[ch];
    d.rw[ch].segment(f, n) += (dt * (1.0 - kGamma)) * d.v[ch].segment(f, n);
    d.rv[ch] = d.v0[ch];
    d.rv[ch].segment(f, n) += dt * ((1.0 - kGamma) * d.i2[ch].segment(f, n) +
                                    (kDelta * inv) * d.g1[ch].segment(f, n) +
                                    ((1.0 - kDelta) * inv) * d.g2[ch].segment(f, n));
    if (!implicit_stage(m, d, ch, d.t + dt, u)) return PlantStatus::kNonFinite;
    d.w[ch] = d.wk[ch];
    d.v[ch] = d.vk[ch];
  }
  return finish_step(m, d, u);
}

// RK4 right-hand side at (wk, vk, t): stage k derivatives into kw[k], kv[k] (free nodes only).
void rk4_rhs(const DistributedModel& m, DistributedData& d, int k, double t, const BoundaryTorque& u) {
  const PlantLayout& lay = m.layouts[d.layout];
  const int n = lay.n_free(), f = lay.first_free;
  gravity_into(m, d.wk[0], d.wk[1], d.h[0], d.h[1]);
  for (int ch = 0; ch < m.n_channels; ++ch) {
    const ChannelOperator& op = m.ops[d.layout][ch];
    double tau = offset_at(u, ch, t);
    if (u.a[ch] != nullptr) tau += u.a[ch]->dot(d.wk[ch]);
    if (u.b[ch] != nullptr) tau += u.b[ch]->dot(d.vk[ch]);
    const double inv = 1.0 / m.params[ch].I_rho;
    d.kw[ch][k].setZero();
    d.kv[ch][k].setZero();
    for (int j = 0; j < n; ++j) {
      const int i = f + j;
      d.kw[ch][k](i) = d.vk[ch](i);
      d.kv[ch][k](i) = linear_row(op, lay, d.wk[ch], j, tau) - op.beta * d.vk[ch](i) + inv * d.h[ch](i);
    }
  }
}

PlantStatus step_rk4(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u) {
  const double dt = m.dt;
  const double c[4] = {0.0, 0.5, 0.5, 1.0};
  for (int k = 0; k < 4; ++k) {
    for (int ch = 0; ch < m.n_channels; ++ch) {
      d.wk[ch] = d.w[ch];
      d.vk[ch] = d.v[ch];
      if (k > 0) {
        d.wk[ch] += (c[k] * dt) * d.kw[ch][k - 1];
        d.vk[ch] += (c[k] * dt) * d.kv[ch][k - 1];
      }
    }
    rk4_rhs(m, d, k, d.t + c[k] * dt, u);
  }
  for (int ch = 0; ch < m.n_channels; ++ch) {
    d.w[ch] += (dt / 6.0) * (d.kw[ch][0] + 2.0 * d.kw[ch][1] + 2.0 * d.kw[ch][2] + d.kw[ch][3]);
    d.v[ch] += (dt / 6.0) * (d.kv[ch][0] + 2.0 * d.kv[ch][1] + 2.0 * d.kv[ch][2] + d.kv[ch][3]);
  }
  return finish_step(m, d, u);
}

}  // namespace

PlantStatus step_distributed(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u) {
  if (m.layouts[d.layout].all_locked) return finish_step(m, d, u);
  return m.scheme == IntegratorScheme::kArs222 ? step_ars222(m, d, u) : step_rk4(m, d, u);
}

void compute_gravity(const DistributedModel& m, DistributedData& d) { gravity_into(m, d.w[0], d.w[1], d.h[0], d.h[1]); }

}  // namespace tentacle
