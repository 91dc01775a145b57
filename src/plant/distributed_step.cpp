// Time stepping of the distributed plant: ARS(2,2,2) IMEX and explicit RK4 (see distributed_plant.hpp).
#include <cmath>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {

namespace {

const double kGamma = 1.0 - 1.0 / std::sqrt(2.0);
const double kDelta = 1.0 - 1.0 / (2.0 * kGamma);
constexpr double kRest = 1.5707963267948966;

// cos and sin of theta_i along the arm by rotation: with d = theta_{i+1} - theta_i small (|d| <= 0.25 rad),
// cos/sin of d from their Taylor series to degree 12/13 (truncation < 3e-17) and the addition theorem, which
// costs a few flops instead of a libm call; larger steps fall back to std::cos/std::sin. Round-off grows like
// i * eps (1e-14 at 100 nodes), far below the discretisation error.
struct CosineWalk {
  double c, s;
  explicit CosineWalk(double th) : c(std::cos(th)), s(std::sin(th)) {}
  void advance(double from, double to) {
    const double d = to - from;
    if (std::abs(d) > 0.25) {
      c = std::cos(to);
      s = std::sin(to);
      return;
    }
    const double d2 = d * d;
    // cos d = 1 - d^2/2! + ... - d^12/12!; sin d = d (1 - d^2/3! + ... + d^12/13!)
    const double cd = 1.0 + d2 * (-1.0 / 2 + d2 * (1.0 / 24 + d2 * (-1.0 / 720 + d2 * (1.0 / 40320 +
                      d2 * (-1.0 / 3628800 + d2 * (1.0 / 479001600))))));
    const double sd = d * (1.0 + d2 * (-1.0 / 6 + d2 * (1.0 / 120 + d2 * (-1.0 / 5040 + d2 * (1.0 / 362880 +
                      d2 * (-1.0 / 39916800 + d2 * (1.0 / 6227020800)))))));
    const double cn = c * cd - s * sd, sn = s * cd + c * sd;
    c = cn;
    s = sn;
  }
};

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
  if (planar) {  // q = pi/2: only cos(theta) is needed, by the rotation recurrence along the arm
    CosineWalk walk(wt(0));
    if (p.gravity == GravityModel::kPaper) {
      const double k = p.rho_b * p.g * p.area, half = 0.5 * m.ds;
      double acc = 0.0, prev = walk.c;
      ht(0) = 0.0;
      for (int i = 1; i < n; ++i) {
        walk.advance(wt(i - 1), wt(i));
        acc += half * (prev + walk.c);
        prev = walk.c;
        ht(i) = k * acc;
      }
    } else {
      const double k = p.rho_b * p.g;
      for (int i = 0; i < n; ++i) {
        if (i > 0) walk.advance(wt(i - 1), wt(i));
        ht(i) = -k * (p.length - m.s(i)) * walk.c;
      }
    }
    hq.setZero();
    return;
  }
  if (p.gravity == GravityModel::kPaper) {
    const double k = p.rho_b * p.g * p.area;
    double acc_t = 0.0, acc_q = 0.0, prev_t = 0.0, prev_q = 0.0;
    for (int i = 0; i < n; ++i) {
      const double ct = std::cos(wt(i)), st = std::sin(wt(i)), cq = std::cos(wq(i)), sq = std::sin(wq(i));
      const double ft = ct * sq, fq = st * cq;
      if (i > 0) {
        acc_t += 0.5 * m.ds * (prev_t + ft);
        acc_q += 0.5 * m.ds * (prev_q + fq);
      }
      prev_t = ft;
      prev_q = fq;
      ht(i) = k * acc_t;
      hq(i) = k * acc_q;
    }
    return;
  }
  const double k = p.rho_b * p.g;
  for (int i = 0; i < n; ++i) {
    const double ct = std::cos(wt(i)), st = std::sin(wt(i)), cq = std::cos(wq(i)), sq = std::sin(wq(i));
    const double arm = p.length - m.s(i);
    ht(i) = -k * arm * ct * sq;
    hq(i) = -k * arm * st * cq;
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

// Implicit stage of ARS222 for one channel, on the free nodes:
//   W = Rw + gd V,  V = Rv + gd (A W - beta V + source + left coupling + tip_gain e tau(W, V)).
// rw: Rw over all nodes (frozen nodes hold their angles); rv: Rv on the free nodes, replaced by V;
// W is written to the free part of wout. Returns false when the feedback makes the stage singular.
bool implicit_stage(const DistributedModel& m, const DistributedData& d, int ch, double ts, const BoundaryTorque& u,
                    const Eigen::VectorXd& rw, Eigen::Ref<Eigen::VectorXd> rv, Eigen::VectorXd& wout) {
  const PlantLayout& lay = m.layouts[d.layout];
  const ChannelOperator& op = m.ops[d.layout][ch];
  const int n = lay.n_free(), f = lay.first_free;
  const double gd = kGamma * m.dt;
  double tau_known = offset_at(u, ch, ts);
  if (u.a[ch] != nullptr) tau_known += u.a[ch]->dot(rw);
  // z = Rv + gd (A Rw + constant terms), as whole-segment expressions
  const auto x = rw.segment(f, n);
  rv.array() += gd * (op.a_diag.array() * x.array() + op.source);
  if (n > 1) {
    rv.tail(n - 1).array() += gd * op.a_lower.tail(n - 1).array() * x.head(n - 1).array();
    rv.head(n - 1).array() += gd * op.a_upper.head(n - 1).array() * x.tail(n - 1).array();
  }
  if (!lay.neumann_left) rv(0) += gd * op.left_coupling * rw(f - 1);
  rv(n - 1) += gd * op.tip_gain * tau_known;
  op.stage.solve_in_place(rv);
  // rank-one feedback correction (Sherman-Morrison)
  if (u.a[ch] != nullptr || u.b[ch] != nullptr) {
    const double denom = 1.0 - d.fb_cu[ch];
    if (denom == 0.0 || !std::isfinite(denom)) return false;
    rv += op.stage_u * (d.fb_c[ch].head(n).dot(rv) / denom);
  }
  wout.segment(f, n) = x + gd * rv;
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
  // stage 1: explicit gravity at the start state y_n = (w, v)
  gravity_into(m, d.w[0], d.w[1], d.g1[0], d.g1[1]);
  // stage 2: Y2 = y_n + dt g f_I(Y2) + dt g f_E(Y1); Y2 into (wk, vk)
  for (int ch = 0; ch < nc; ++ch) {
    const double inv = 1.0 / m.params[ch].I_rho;
    auto V2 = d.vk[ch].segment(f, n);
    V2 = d.v[ch].segment(f, n) + (gd * inv) * d.g1[ch].segment(f, n);
    d.rv[ch].segment(f, n) = V2;  // Rv of stage 2, for I2 below
    d.wk[ch] = d.w[ch];
    if (!implicit_stage(m, d, ch, d.t + gd, u, d.w[ch], V2, d.wk[ch])) return PlantStatus::kNonFinite;
    // I2 = f_I(Y2) on v, from the stage equation V2 = Rv + gd I2
    d.i2[ch].segment(f, n) = (V2 - d.rv[ch].segment(f, n)) / gd;
  }
  gravity_into(m, d.wk[0], d.wk[1], d.g2[0], d.g2[1]);
  // stage 3: Y3 = y_n + dt((1-g) f_I(Y2) + g f_I(Y3) + delta f_E(Y1) + (1-delta) f_E(Y2)); y_{n+1} = Y3
  for (int ch = 0; ch < nc; ++ch) {
    const double inv = 1.0 / m.params[ch].I_rho;
    d.rw[ch] = d.w[ch];
    d.rw[ch].segment(f, n) += (dt * (1.0 - kGamma)) * d.vk[ch].segment(f, n);
    auto V3 = d.v[ch].segment(f, n);
    V3 += dt * ((1.0 - kGamma) * d.i2[ch].segment(f, n) + (kDelta * inv) * d.g1[ch].segment(f, n) +
                ((1.0 - kDelta) * inv) * d.g2[ch].segment(f, n));
    if (!implicit_stage(m, d, ch, d.t + dt, u, d.rw[ch], V3, d.w[ch])) return PlantStatus::kNonFinite;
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
