#include "tentacle/plant/distributed_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace tentacle {

namespace {

constexpr double kRest = std::numbers::pi / 2.0;
const double kGamma = 1.0 - 1.0 / std::sqrt(2.0);  // ARS(2,2,2) implicit diagonal

int segment_end_node(const PlantSpec& p, int k) {  // node index of s_k (k = 0..K)
  if (k == 0) return 0;
  return static_cast<int>(std::lround(p.segments[k - 1] / p.length * p.nodes));
}

// (1 + g beta) I - g^2 A, factored, and its torque column u = matrix^{-1} (g tip_gain e_last)
void build_stage(const ChannelOperator& op, double g, double dt, ImplicitStage& st) {
  const int n = static_cast<int>(op.a_diag.size());
  st.g = g;
  const Eigen::VectorXd lo = -g * g * op.a_lower, up = -g * g * op.a_upper;
  const Eigen::VectorXd di = Eigen::VectorXd::Constant(n, 1.0 + g * op.beta) - g * g * op.a_diag;
  if (!st.matrix.factor(lo, di, up))
    throw std::runtime_error("distributed plant: the implicit stage matrix is singular (dt = " + std::to_string(dt) +
                             ")");
  st.u = Eigen::VectorXd::Zero(n);
  st.u(n - 1) = g * op.tip_gain;
  st.matrix.solve_in_place(st.u);
}

ChannelOperator build_operator(const PlantSpec& p, const ChannelParams& cp, double sigma_c, const PlantLayout& lay,
                               IntegratorScheme scheme, double dt) {
  ChannelOperator op;
  const int n = lay.n_free();
  if (n == 0) return op;
  const double ds = p.length / p.nodes;
  const double e = cp.EI / (cp.I_rho * ds * ds);
  const double cdiag = sigma_c * cp.c / cp.I_rho;
  op.a_lower = Eigen::VectorXd::Constant(n, e);
  op.a_upper = Eigen::VectorXd::Constant(n, e);
  op.a_diag = Eigen::VectorXd::Constant(n, -2.0 * e + cdiag);
  op.a_off = e;
  op.a_mid = -2.0 * e + cdiag;
  // right end: ghost node carries the torque, w_ss = (2 w_{n-1} - 2 w_n + 2 ds tau / EI) / ds^2
  op.a_lower(n - 1) = 2.0 * e;
  op.a_upper(n - 1) = 0.0;
  op.tip_gain = 2.0 / (cp.I_rho * ds);
  // left end: neumann base (mirror node) or a frozen node to the left (Dirichlet)
  op.a_lower(0) = 0.0;
  if (lay.neumann_left) {
    if (n > 1) op.a_upper(0) = 2.0 * e;
  } else {
    op.left_coupling = (n == 1 ? 2.0 : 1.0) * e;
  }
  op.source = -cdiag * kRest;
  op.beta = cp.b / cp.I_rho;
  if (scheme == IntegratorScheme::kArs222 || scheme == IntegratorScheme::kSbdf2)
    build_stage(op, kGamma * dt, dt, op.ars);
  if (scheme == IntegratorScheme::kSbdf2) build_stage(op, 2.0 * dt / 3.0, dt, op.bdf);
  return op;
}

}  // namespace

PlantLayout make_layout(const PlantSpec& p, const std::vector<int>& locked) {
  const int K = static_cast<int>(p.segments.size());
  std::vector<bool> is_locked(K + 1, false);
  for (int k : locked) is_locked.at(k) = true;
  PlantLayout lay;
  lay.locked = locked;
  if (static_cast<int>(locked.size()) == K) {
    lay.all_locked = true;
    return lay;
  }
  int first_seg = 1, last_seg = K;  // free segments form [first_seg, last_seg]
  while (first_seg <= K && is_locked[first_seg]) ++first_seg;
  while (last_seg >= 1 && is_locked[last_seg]) --last_seg;
  for (int k = first_seg; k <= last_seg; ++k)
    if (is_locked[k]) throw std::invalid_argument("make_layout: locked segments must form a prefix or a suffix");
  const int start_node = segment_end_node(p, first_seg - 1);
  lay.last_free = segment_end_node(p, last_seg);
  if (start_node == 0 && p.base == BaseCondition::kNeumann) {
    lay.first_free = 0;
    lay.neumann_left = true;
  } else {
    lay.first_free = start_node + 1;  // node start_node is clamped (base) or frozen (lock)
  }
  return lay;
}

DistributedModel compile_distributed(const PlantSpec& plant, const IntegratorSpec& integ,
                                     const std::vector<std::vector<int>>& lock_patterns) {
  DistributedModel m;
  m.spec = plant;
  m.scheme = integ.scheme;
  m.dt = integ.dt;
  m.max_angle = integ.max_angle;
  m.n_channels = plant.dimension == 3 ? 2 : 1;
  m.n_nodes = plant.nodes + 1;
  m.ds = plant.length / plant.nodes;
  m.s = Eigen::VectorXd::LinSpaced(m.n_nodes, 0.0, plant.length);
  m.params = {plant.theta, plant.q};
  m.sigma_c = plant.c_sign;
  for (const auto& locked : lock_patterns) {
    m.layouts.push_back(make_layout(plant, locked));
    std::array<ChannelOperator, 2> ops;
    for (int ch = 0; ch < m.n_channels; ++ch)
      ops[ch] = build_operator(plant, m.params[ch], m.sigma_c, m.layouts.back(), m.scheme, m.dt);
    m.ops.push_back(std::move(ops));
  }
  if (m.layouts.empty()) {
    m.layouts.push_back(make_layout(plant, {}));
    std::array<ChannelOperator, 2> ops;
    for (int ch = 0; ch < m.n_channels; ++ch)
      ops[ch] = build_operator(plant, m.params[ch], m.sigma_c, m.layouts.back(), m.scheme, m.dt);
    m.ops.push_back(std::move(ops));
  }
  return m;
}

std::array<Eigen::VectorXd, 2> initial_shape(const DistributedModel& m) {
  const auto& ic = m.spec.initial;
  const double l = m.spec.length;
  std::array<Eigen::VectorXd, 2> w{Eigen::VectorXd::Constant(m.n_nodes, kRest),
                                   Eigen::VectorXd::Constant(m.n_nodes, kRest)};
  for (int ch = 0; ch < 2; ++ch) {
    if (ch == 1 && m.n_channels == 1) break;
    for (int i = 0; i < m.n_nodes; ++i) {
      const double s = m.s(i);
      double val = kRest;
      switch (ic.kind) {
        case InitialShapeSpec::Kind::kStraight:
          break;
        case InitialShapeSpec::Kind::kConstantCurvature:
          val = kRest + ic.kappa[ch] * s;
          break;
        case InitialShapeSpec::Kind::kMode: {
          // clamped-free: sin((n - 1/2) pi s / l); neumann-free: cos(n pi s / l)
          const double n = ic.mode;
          const double phi = m.spec.base == BaseCondition::kClamped
                                 ? std::sin((n - 0.5) * std::numbers::pi * s / l)
                                 : std::cos(n * std::numbers::pi * s / l);
          val = kRest + ic.amplitude[ch] * phi;
          break;
        }
        case InitialShapeSpec::Kind::kTable: {
          const auto& ys = ch == 0 ? ic.theta : ic.q;
          if (ys.empty()) break;
          const auto it = std::upper_bound(ic.s.begin(), ic.s.end(), s);
          const std::size_t j = std::clamp<std::size_t>(it - ic.s.begin(), 1, ic.s.size() - 1);
          const double f = (s - ic.s[j - 1]) / (ic.s[j] - ic.s[j - 1]);
          val = ys[j - 1] + f * (ys[j] - ys[j - 1]);
          break;
        }
      }
      w[ch](i) = val;
    }
  }
  return w;
}

DistributedData make_distributed_data(const DistributedModel& m) {
  DistributedData d;
  const int n = m.n_nodes;
  d.w = initial_shape(m);
  for (int ch = 0; ch < 2; ++ch) {
    d.v[ch] = Eigen::VectorXd::Zero(n);
    d.lock_ref[ch] = d.w[ch];
    d.h[ch] = Eigen::VectorXd::Zero(n);
    for (auto* x : {&d.rv[ch], &d.i2[ch], &d.g1[ch], &d.g2[ch], &d.wk[ch], &d.vk[ch], &d.fb_a[ch], &d.fb_b[ch],
                    &d.fb_ars.c[ch],
                    &d.fb_bdf.c[ch], &d.w_prev[ch], &d.v_prev[ch], &d.h_prev[ch]})
      *x = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < 4; ++k) {
      d.kw[ch][k] = Eigen::VectorXd::Zero(n);
      d.kv[ch][k] = Eigen::VectorXd::Zero(n);
    }
  }
  d.layout = 0;
  set_layout(m, d, 0);
  return d;
}

void set_layout(const DistributedModel& m, DistributedData& d, int layout) {
  if (layout < 0 || layout >= static_cast<int>(m.layouts.size()))
    throw std::invalid_argument("set_layout: layout " + std::to_string(layout) + " out of range [0, " +
                                std::to_string(m.layouts.size()) + ")");
  d.layout = layout;
  const PlantLayout& lay = m.layouts[layout];
  for (int ch = 0; ch < m.n_channels; ++ch) {
    d.lock_ref[ch] = d.w[ch];
    for (int i = 0; i < m.n_nodes; ++i) {
      const bool free = !lay.all_locked && i >= lay.first_free && i <= lay.last_free;
      if (!free) d.v[ch](i) = 0.0;
    }
  }
  set_feedback(m, d, {nullptr, nullptr}, {nullptr, nullptr});
}

void set_feedback(const DistributedModel& m, DistributedData& d, const std::array<const Eigen::VectorXd*, 2>& a,
                  const std::array<const Eigen::VectorXd*, 2>& b) {
  const PlantLayout& lay = m.layouts[d.layout];
  for (int ch = 0; ch < m.n_channels; ++ch) {
    if (a[ch] != nullptr && a[ch]->size() != m.n_nodes)
      throw std::invalid_argument("set_feedback: a has size " + std::to_string(a[ch]->size()) + ", expected " +
                                  std::to_string(m.n_nodes));
    if (b[ch] != nullptr && b[ch]->size() != m.n_nodes)
      throw std::invalid_argument("set_feedback: b has size " + std::to_string(b[ch]->size()) + ", expected " +
                                  std::to_string(m.n_nodes));
  }
  restart_history(d);
  for (int ch = 0; ch < 2; ++ch) {  // owned copies (same size as preallocated: no allocation)
    const bool on = ch < m.n_channels;
    d.has_fb_a[ch] = on && a[ch] != nullptr;
    d.has_fb_b[ch] = on && b[ch] != nullptr;
    if (d.has_fb_a[ch]) d.fb_a[ch] = *a[ch];
    if (d.has_fb_b[ch]) d.fb_b[ch] = *b[ch];
  }
  for (int ch = 0; ch < m.n_channels; ++ch) {
    const ChannelOperator& op = m.ops[d.layout][ch];
    for (auto [fb, st] : {std::pair{&d.fb_ars, &op.ars}, std::pair{&d.fb_bdf, &op.bdf}}) {
      fb->cu[ch] = 0.0;
      fb->c[ch].setZero();
      if ((a[ch] == nullptr && b[ch] == nullptr) || lay.all_locked || st->g == 0.0) continue;
      // c = g a + b on the free nodes: the torque's dependence on the stage unknown V (W = Rw + g V)
      const int n = lay.n_free();
      for (int k = 0; k < n; ++k) {
        const int i = lay.first_free + k;
        double c = 0.0;
        if (a[ch] != nullptr) c += st->g * (*a[ch])(i);
        if (b[ch] != nullptr) c += (*b[ch])(i);
        fb->c[ch](k) = c;
      }
      fb->cu[ch] = fb->c[ch].head(n).dot(st->u);
    }
  }
}

void restart_history(DistributedData& d) { d.history = false; }

double energy(const DistributedModel& m, const DistributedData& d, const Channels& tau) {
  const PlantLayout& lay = m.layouts[d.layout];
  if (lay.all_locked) return 0.0;
  double e = 0.0;
  for (int ch = 0; ch < m.n_channels; ++ch) {
    const auto& cp = m.params[ch];
    const auto& w = d.w[ch];
    const auto& v = d.v[ch];
    for (int i = lay.first_free; i <= lay.last_free; ++i) {
      const bool half = (i == lay.last_free) || (i == lay.first_free && lay.neumann_left);
      const double mu = half ? 0.5 * m.ds : m.ds;
      const double dw = w(i) - kRest;
      e += mu * (0.5 * cp.I_rho * v(i) * v(i) - 0.5 * m.sigma_c * cp.c * dw * dw);
    }
    const int left = lay.neumann_left ? lay.first_free : lay.first_free - 1;
    for (int i = left; i < lay.last_free; ++i) {
      const double dw = w(i + 1) - w(i);
      e += 0.5 * cp.EI * dw * dw / m.ds;
    }
    e -= tau[ch] * (w(lay.last_free) - kRest);
  }
  return e;
}

const char* to_string(PlantStatus s) {
  switch (s) {
    case PlantStatus::kOk: return "ok";
    case PlantStatus::kNonFinite: return "non_finite";
    case PlantStatus::kDiverged: return "diverged";
  }
  return "unknown";
}

}  // namespace tentacle
