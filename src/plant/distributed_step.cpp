// Time stepping of the distributed plant: ARS(2,2,2) and SBDF2 IMEX, explicit RK4 (see distributed_plant.hpp).
#include <cmath>

#include "distributed_gravity.hpp"
#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {

namespace {

const double kGamma = 1.0 - 1.0 / std::sqrt(2.0);
const double kDelta = 1.0 - 1.0 / (2.0 * kGamma);

double offset_at(const BoundaryTorque& u, int ch, double t) {
  return u.schedule != nullptr ? u.schedule->eval(ch, t - u.schedule_t0) : u.offset[ch];
}

// a . w of the law with a rigid locked suffix folded into the last free node L (SuffixFeedback): the suffix's
// entries of w are not read (they may be stale inside a step), w_L stands for them.
double law_aw(const DistributedData& d, const Eigen::VectorXd& a, const Eigen::VectorXd& w, int ch) {
  const SuffixFeedback& f = d.fb_suffix;
  if (!f.active) return a.dot(w);
  const int L = f.last_free;
  return a.head(L + 1).dot(w.head(L + 1)) + f.a_sum[ch] * w(L) + f.a_const[ch];
}

// b . v of the law, suffix folded likewise (v_i = v_L on the suffix).
double law_bv(const DistributedData& d, const Eigen::VectorXd& b, const Eigen::VectorXd& v, int ch) {
  const SuffixFeedback& f = d.fb_suffix;
  if (!f.active) return b.dot(v);
  const int L = f.last_free;
  return b.head(L + 1).dot(v.head(L + 1)) + f.b_sum[ch] * v(L);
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

// V <- V0 + s u, W <- Rw + g V on the free nodes (w holds Rw on entry); distinct arrays (vectorised pass)
void stage_update(double* __restrict v, const double* __restrict u, double* __restrict w, int n, double s, double g) {
  for (int k = 0; k < n; ++k) {
    const double vk = v[k] + s * u[k];
    v[k] = vk;
    w[k] += g * vk;
  }
}

// One implicit stage for one channel, on the free nodes (coefficient g = st.g):
//   W = Rw + g V,  V = Rv + g (A W - beta V + source + left coupling + tip_gain e tau(W, V)).
// w: Rw over all nodes on entry (frozen nodes hold their angles), W on the free nodes on return; rv: Rv on the
// free nodes, replaced by V. tau_end (if not null) receives tau(W, V): with c = g a + b on the free nodes,
// tau = tau_known + c . V and the Sherman-Morrison scalar s is exactly c . V (frozen nodes: a . w is in
// tau_known, v = 0; a rigid locked suffix: its a and b are folded into the last free node, law_aw and c).
// Returns false when the feedback makes the stage singular.
bool implicit_stage(const DistributedModel& m, const DistributedData& d, int ch, double ts, const BoundaryTorque& u,
                    const ImplicitStage& st, const FeedbackCache& fb, Eigen::VectorXd& w, Eigen::Ref<Eigen::VectorXd> rv,
                    double* tau_end = nullptr) {
  const PlantLayout& lay = m.layouts[d.layout];
  const ChannelOperator& op = m.ops[d.layout][ch];
  const int n = lay.n_free(), f = lay.first_free;
  const double gd = st.g;
  double tau_known = offset_at(u, ch, ts);
  if (u.a[ch] != nullptr) tau_known += law_aw(d, *u.a[ch], w, ch);
  // z = Rv + gd (A Rw + constant terms): the uniform interior rows in one pass, the two end rows in full
  const auto x = w.segment(f, n);
  if (n > 2)
    rv.segment(1, n - 2).array() += gd * (op.a_off * (x.head(n - 2) + x.tail(n - 2)).array() +
                                          op.a_mid * x.segment(1, n - 2).array() + op.source);
  rv(0) += gd * linear_row(op, lay, w, 0, tau_known);
  if (n > 1) rv(n - 1) += gd * linear_row(op, lay, w, n - 1, tau_known);
  st.matrix.solve_in_place(rv);
  // rank-one feedback correction (Sherman-Morrison): V = V0 + s u, s = c . V0 / (1 - c . u), so c . V = s
  double s = 0.0;
  if (u.a[ch] != nullptr || u.b[ch] != nullptr) {
    // 1 - c.u vanishing against its terms: the law makes the stage singular (PlantStatus::kSingularFeedback)
    const double denom = 1.0 - fb.cu[ch];
    if (!std::isfinite(denom) || std::abs(denom) <= 1e-10 * (1.0 + std::abs(fb.cu[ch]))) return false;
    s = fb.c[ch].head(n).dot(rv) / denom;
  }
  stage_update(rv.data(), st.u.data(), w.data() + f, n, s, gd);
  if (tau_end != nullptr) *tau_end = tau_known + s;
  return true;
}

// rigid locked suffix follows the last free node; torque at the end of the step (tau_stage: the last implicit
// stage's, used when no suffix moved after it); guards
PlantStatus finish_step(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u,
                        const Channels* tau_stage = nullptr) {
  const PlantLayout& lay = m.layouts[d.layout];
  d.t += m.dt;
  PlantStatus st = PlantStatus::kOk;
  const bool suffix = !lay.all_locked && lay.last_free + 1 < m.n_nodes;
  for (int ch = 0; ch < m.n_channels; ++ch) {
    if (suffix) {
      const int L = lay.last_free;
      for (int i = L + 1; i < m.n_nodes; ++i) {
        d.w[ch](i) = d.w[ch](L) + d.lock_ref[ch](i) - d.lock_ref[ch](L);
        d.v[ch](i) = d.v[ch](L);
      }
    }
    double tau = 0.0;
    if (tau_stage != nullptr) {
      tau = (*tau_stage)[ch];  // the law at the end-of-step state, suffix folded (implicit_stage)
    } else {
      tau = offset_at(u, ch, d.t);
      if (u.a[ch] != nullptr) tau += u.a[ch]->dot(d.w[ch]);
      if (u.b[ch] != nullptr) tau += u.b[ch]->dot(d.v[ch]);
    }
    d.tau[ch] = tau;
    // a NaN or inf anywhere makes a sum non-finite (a max may skip a NaN)
    if (!std::isfinite(d.w[ch].sum() + d.v[ch].sum() + tau)) return PlantStatus::kNonFinite;
    if (d.w[ch].cwiseAbs().maxCoeff() > m.max_angle) st = PlantStatus::kDiverged;
  }
  return st;
}

PlantStatus step_ars222(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u) {
  const PlantLayout& lay = m.layouts[d.layout];
  const int nc = m.n_channels, n = lay.n_free(), f = lay.first_free;
  const double dt = m.dt, gd = kGamma * dt;
  Channels tau{0.0, 0.0};
  // stage 1: explicit gravity at the start state y_n = (w, v)
  gravity_into(m, d.layout, d.tip_force, d.w[0], d.w[1], d.g1[0], d.g1[1]);
  // stage 2: Y2 = y_n + dt g f_I(Y2) + dt g f_E(Y1); Y2 into (wk, vk)
  for (int ch = 0; ch < nc; ++ch) {
    const double inv = 1.0 / m.params[ch].I_rho;
    auto V2 = d.vk[ch].segment(f, n);
    V2 = d.v[ch].segment(f, n) + (gd * inv) * d.g1[ch].segment(f, n);
    d.rv[ch].segment(f, n) = V2;  // Rv of stage 2, for I2 below
    d.wk[ch] = d.w[ch];
    if (!implicit_stage(m, d, ch, d.t + gd, u, m.ops[d.layout][ch].ars, d.fb_ars, d.wk[ch], V2))
      return PlantStatus::kSingularFeedback;
    // I2 = f_I(Y2) on v, from the stage equation V2 = Rv + gd I2
    d.i2[ch].segment(f, n) = (V2 - d.rv[ch].segment(f, n)) * (1.0 / gd);
  }
  gravity_into(m, d.layout, d.tip_force, d.wk[0], d.wk[1], d.g2[0], d.g2[1]);
  // stage 3: Y3 = y_n + dt((1-g) f_I(Y2) + g f_I(Y3) + delta f_E(Y1) + (1-delta) f_E(Y2)); y_{n+1} = Y3
  for (int ch = 0; ch < nc; ++ch) {
    const double inv = 1.0 / m.params[ch].I_rho;
    d.w[ch].segment(f, n) += (dt * (1.0 - kGamma)) * d.vk[ch].segment(f, n);  // Rw of stage 3, in place
    auto V3 = d.v[ch].segment(f, n);
    V3 += dt * ((1.0 - kGamma) * d.i2[ch].segment(f, n) + (kDelta * inv) * d.g1[ch].segment(f, n) +
                ((1.0 - kDelta) * inv) * d.g2[ch].segment(f, n));
    if (!implicit_stage(m, d, ch, d.t + dt, u, m.ops[d.layout][ch].ars, d.fb_ars, d.w[ch], V3, &tau[ch]))
      return PlantStatus::kSingularFeedback;
  }
  return finish_step(m, d, u, &tau);
}

// One pass over the free nodes of a channel: (w, v) <- (Rw, Rv) of SBDF2 in place, (w_prev, v_prev) <- (w, v).
// gi = g / I_rho. The six arrays are distinct (restrict: the compiler vectorises the pass).
void bdf2_history_pass(double* __restrict w, double* __restrict v, double* __restrict wp, double* __restrict vp,
                       const double* __restrict h, const double* __restrict hp, int n, double gi) {
  constexpr double kThird = 1.0 / 3.0;
  for (int k = 0; k < n; ++k) {
    const double wn = w[k], vn = v[k];
    w[k] = (4.0 * wn - wp[k]) * kThird;
    v[k] = (4.0 * vn - vp[k]) * kThird + gi * (2.0 * h[k] - hp[k]);
    wp[k] = wn;
    vp[k] = vn;
  }
}

// the torque offset jumps between the previous step and this one (restart rule of SBDF2)
bool torque_jumped(const DistributedModel& m, const DistributedData& d, const BoundaryTorque& u) {
  if (u.schedule != nullptr) return u.schedule->jumps_in(d.t - m.dt - u.schedule_t0, d.t - u.schedule_t0);
  return u.offset != d.offset_prev;
}

// SBDF2 (distributed_plant.hpp): with g = 2 dt / 3, per channel on the free nodes
//   Rw = (4 w_n - w_{n-1}) / 3,  Rv = (4 v_n - v_{n-1}) / 3 + (g / I_rho) (2 h(w_n) - h(w_{n-1})),
// then the implicit stage W = Rw + g V, V = Rv + g f_I(W, V) gives y_{n+1} = (W, V). Without history (or after
// a torque jump) one ARS222 step instead, which records y_n and h(w_n) as the history.
PlantStatus step_sbdf2(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u) {
  const PlantLayout& lay = m.layouts[d.layout];
  const int nc = m.n_channels, n = lay.n_free(), f = lay.first_free;
  const bool jumped = torque_jumped(m, d, u);
  d.offset_prev = u.offset;
  if (!d.history || jumped) {
    for (int ch = 0; ch < nc; ++ch) {
      d.w_prev[ch].segment(f, n) = d.w[ch].segment(f, n);
      d.v_prev[ch].segment(f, n) = d.v[ch].segment(f, n);
    }
    const PlantStatus st = step_ars222(m, d, u);  // h(w_n) is its first gravity evaluation, in g1
    for (int ch = 0; ch < nc; ++ch) d.g1[ch].swap(d.h_prev[ch]);
    d.history = true;
    return st;
  }
  gravity_into(m, d.layout, d.tip_force, d.w[0], d.w[1], d.g1[0], d.g1[1]);
  Channels tau{0.0, 0.0};
  for (int ch = 0; ch < nc; ++ch) {
    const ImplicitStage& st = m.ops[d.layout][ch].bdf;
    bdf2_history_pass(d.w[ch].data() + f, d.v[ch].data() + f, d.w_prev[ch].data() + f, d.v_prev[ch].data() + f,
                      d.g1[ch].data() + f, d.h_prev[ch].data() + f, n, st.g / m.params[ch].I_rho);
    if (!implicit_stage(m, d, ch, d.t + m.dt, u, st, d.fb_bdf, d.w[ch], d.v[ch].segment(f, n), &tau[ch]))
      return PlantStatus::kSingularFeedback;
    d.g1[ch].swap(d.h_prev[ch]);
  }
  return finish_step(m, d, u, &tau);
}

// RK4 right-hand side at (wk, vk, t): stage k derivatives into kw[k], kv[k] (free nodes only).
void rk4_rhs(const DistributedModel& m, DistributedData& d, int k, double t, const BoundaryTorque& u) {
  const PlantLayout& lay = m.layouts[d.layout];
  const int n = lay.n_free(), f = lay.first_free;
  gravity_into(m, d.layout, d.tip_force, d.wk[0], d.wk[1], d.h[0], d.h[1]);
  for (int ch = 0; ch < m.n_channels; ++ch) {
    const ChannelOperator& op = m.ops[d.layout][ch];
    double tau = offset_at(u, ch, t);
    if (u.a[ch] != nullptr) tau += law_aw(d, *u.a[ch], d.wk[ch], ch);
    if (u.b[ch] != nullptr) tau += law_bv(d, *u.b[ch], d.vk[ch], ch);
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
  switch (m.scheme) {
    case IntegratorScheme::kArs222: return step_ars222(m, d, u);
    case IntegratorScheme::kSbdf2: return step_sbdf2(m, d, u);
    case IntegratorScheme::kRk4: return step_rk4(m, d, u);
  }
  return PlantStatus::kNonFinite;
}

}  // namespace tentacle
