#include "tentacle/plant/distributed_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {

namespace {

constexpr double kRest = std::numbers::pi / 2.0;
const double kGamma = 1.0 - 1.0 / std::sqrt(2.0);  // ARS(2,2,2) implicit diagonal

int segment_end_node(const PlantSpec& p, int k) {  // node index of s_k (k = 0..K)
  if (k == 0) return 0;
  return static_cast<int>(std::lround(p.segments[k - 1] / p.length * p.nodes));
}

// the Thomas recurrence of Tridiagonal::factor, checked with a relative tolerance: false when a pivot
// d_i - l_i c'_{i-1} vanishes against its terms (scale_i: the magnitude of the terms that make up d_i), i.e. the
// stage matrix is singular to working precision
bool pivots_regular(const Eigen::VectorXd& lo, const Eigen::VectorXd& di, const Eigen::VectorXd& up,
                    const Eigen::VectorXd& scale) {
  double c_prev = 0.0;
  for (Eigen::Index i = 0; i < di.size(); ++i) {
    const double t = i > 0 ? lo(i) * c_prev : 0.0, pivot = di(i) - t;
    if (!std::isfinite(pivot) || std::abs(pivot) <= 1e-12 * (scale(i) + std::abs(t))) return false;
    c_prev = (i + 1 < di.size() ? up(i) : 0.0) / pivot;
  }
  return true;
}

// (1 + g beta) I - g^2 A, factored, and its torque column u = matrix^{-1} (g tip_gain e_last); false when singular
bool build_stage(const ChannelOperator& op, double g, ImplicitStage& st) {
  const int n = static_cast<int>(op.a_diag.size());
  st.g = g;
  const Eigen::VectorXd lo = -g * g * op.a_lower, up = -g * g * op.a_upper;
  const Eigen::VectorXd di = Eigen::VectorXd::Constant(n, 1.0 + g * op.beta) - g * g * op.a_diag;
  const Eigen::VectorXd scale = Eigen::VectorXd::Constant(n, 1.0 + g * op.beta) + g * g * op.a_diag.cwiseAbs();
  if (!pivots_regular(lo, di, up, scale) || !st.matrix.factor(lo, di, up)) return false;
  st.u = Eigen::VectorXd::Zero(n);
  st.u(n - 1) = g * op.tip_gain;
  st.matrix.solve_in_place(st.u);
  return st.u.allFinite();
}

// the operator of one channel on one layout; a singular stage matrix goes to diags as an integrator.dt problem
ChannelOperator build_operator(const PlantSpec& p, const ChannelParams& cp, double sigma_c, const PlantLayout& lay,
                               IntegratorScheme scheme, double dt, const std::string& where, Diagnostics& diags) {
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
  const auto stage = [&](double g, ImplicitStage& st, const char* name) {
    if (build_stage(op, g, st)) return;
    diags.add("integrator.dt", format_number(dt),
              std::string("the implicit ") + name + " stage matrix (1 + g b / I_rho) I - g^2 A (g = " + format_number(g) +
                  " s) of " + where + " is singular: the C term c / I_rho = " + format_number(cp.c / cp.I_rho) +
                  " 1/s^2 outweighs elasticity and damping at this step; reduce integrator.dt");
  };
  if (scheme == IntegratorScheme::kArs222 || scheme == IntegratorScheme::kSbdf2) stage(kGamma * dt, op.ars, "ARS222");
  if (scheme == IntegratorScheme::kSbdf2) stage(2.0 * dt / 3.0, op.bdf, "SBDF2");
  return op;
}

std::string int_list(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

// The rules of compile_distributed (distributed_plant.hpp), every problem at once.
Diagnostics validate_distributed(const PlantSpec& p, const IntegratorSpec& integ,
                                 const std::vector<std::vector<int>>& patterns) {
  Diagnostics d;
  const auto positive = [&](const std::string& f, double v) {
    if (!(v > 0.0) || !std::isfinite(v)) d.add(f, format_number(v), "must be > 0 and finite");
  };
  const auto non_negative = [&](const std::string& f, double v) {
    if (!(v >= 0.0) || !std::isfinite(v)) d.add(f, format_number(v), "must be >= 0 and finite");
  };
  positive("plant.length", p.length);
  const bool l_ok = p.length > 0.0 && std::isfinite(p.length);
  if (p.nodes < 2 || p.nodes > 100000) d.add("plant.nodes", std::to_string(p.nodes), "must be in [2, 100000]");
  if (p.dimension != 2 && p.dimension != 3) d.add("plant.dimension", std::to_string(p.dimension), "must be 2 or 3");
  if (p.c_sign != 1 && p.c_sign != -1) d.add("plant.c_sign", std::to_string(p.c_sign), "must be +1 or -1");
  for (int ch = 0; ch < (p.dimension == 3 ? 2 : 1); ++ch) {
    const ChannelParams& cp = ch == 0 ? p.theta : p.q;
    const std::string f = ch == 0 ? "plant.theta" : "plant.q";
    positive(f + ".I_rho", cp.I_rho);
    positive(f + ".EI", cp.EI);
    non_negative(f + ".b", cp.b);
    non_negative(f + ".c", cp.c);
  }
  positive("integrator.dt", integ.dt);
  positive("integrator.max_angle", integ.max_angle);
  const auto& seg = p.segments;
  const int K = static_cast<int>(seg.size());
  if (seg.empty()) d.add("plant.segments", "[]", "must list the segment ends s_1 < ... < s_K = plant.length");
  bool seg_ok = !seg.empty();
  for (int k = 0; k < K; ++k) {
    const double prev = k == 0 ? 0.0 : seg[k - 1];
    if (!(seg[k] > prev) || !std::isfinite(seg[k])) {
      d.add("plant.segments[" + std::to_string(k) + "]", format_number(seg[k]),
            "must be finite and > " + format_number(prev) + " (strictly increasing from the base)");
      seg_ok = false;
    }
  }
  if (seg_ok && l_ok && std::abs(seg.back() - p.length) > 1e-12 * p.length) {
    d.add("plant.segments[" + std::to_string(K - 1) + "]", format_number(seg.back()),
          "the last segment end must equal plant.length = " + format_number(p.length));
    seg_ok = false;
  }
  // segment ends on grid nodes: the lock boundary is never moved silently
  if (seg_ok && l_ok && p.nodes >= 2 && p.nodes <= 100000) {
    const auto fits = [&](int N) {
      for (double sk : seg) {
        const double r = sk * N / p.length;
        if (std::abs(r - std::round(r)) > 1e-9) return false;
      }
      return true;
    };
    if (!fits(p.nodes)) {
      int suggest = 0;
      for (int N = p.nodes + 1; N <= 100000 && suggest == 0; ++N)
        if (fits(N)) suggest = N;
      for (int k = 0; k < K; ++k) {
        const double r = seg[k] * p.nodes / p.length;
        if (std::abs(r - std::round(r)) <= 1e-9) continue;
        d.add("plant.segments[" + std::to_string(k) + "]", format_number(seg[k]),
              "must lie on a grid node of plant.nodes = " + std::to_string(p.nodes) + " (nearest: s = " +
                  format_number(std::floor(r) * p.length / p.nodes) + " and s = " + format_number(std::ceil(r) * p.length / p.nodes) + "); " +
                  (suggest > 0 ? "plant.nodes = " + std::to_string(suggest) + " puts every segment end on a node"
                               : std::string("no plant.nodes up to 100000 puts every segment end on a node")));
      }
    }
  }
  for (std::size_t j = 0; j < patterns.size(); ++j) {
    check_lock_pattern(d, "lock_patterns[" + std::to_string(j) + "]", patterns[j], K);
  }
  return d;
}

// SuffixFeedback of the active layout for the law (a, b); lock_ref must hold the phase's lock angles.
void fold_suffix_feedback(const DistributedModel& m, DistributedData& d, const std::array<const Eigen::VectorXd*, 2>& a,
                          const std::array<const Eigen::VectorXd*, 2>& b) {
  const PlantLayout& lay = m.layouts[d.layout];
  SuffixFeedback& f = d.fb_suffix;
  f = SuffixFeedback{};
  f.last_free = lay.last_free;
  if (lay.all_locked || lay.last_free + 1 >= m.n_nodes) return;
  const int L = lay.last_free;
  for (int ch = 0; ch < m.n_channels; ++ch) {
    if ((a[ch] != nullptr && a[ch]->size() != m.n_nodes) || (b[ch] != nullptr && b[ch]->size() != m.n_nodes))
      return;  // set_feedback throws on the size
    for (int i = L + 1; i < m.n_nodes; ++i) {
      if (a[ch] != nullptr) {
        f.a_sum[ch] += (*a[ch])(i);
        f.a_const[ch] += (*a[ch])(i) * (d.lock_ref[ch](i) - d.lock_ref[ch](L));
      }
      if (b[ch] != nullptr) f.b_sum[ch] += (*b[ch])(i);
    }
    f.active = f.active || a[ch] != nullptr || b[ch] != nullptr;
  }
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
  if (Diagnostics diags = validate_distributed(plant, integ, lock_patterns); !diags.ok()) throw InputError(diags);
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
  Diagnostics singular;
  const auto add_layout = [&](const std::vector<int>& locked) {
    m.layouts.push_back(make_layout(plant, locked));
    std::array<ChannelOperator, 2> ops;
    for (int ch = 0; ch < m.n_channels; ++ch)
      ops[ch] = build_operator(plant, m.params[ch], m.sigma_c, m.layouts.back(), m.scheme, m.dt,
                               std::string(ch == 0 ? "plant.theta" : "plant.q") + " with locked = " + int_list(locked),
                               singular);
    m.ops.push_back(std::move(ops));
  };
  for (const auto& locked : lock_patterns) add_layout(locked);
  if (m.layouts.empty()) add_layout({});
  if (!singular.ok()) throw InputError(singular);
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
  fold_suffix_feedback(m, d, a, b);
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
      // a rigid locked suffix moves with the last free node: its feedback acts there (SuffixFeedback)
      fb->c[ch](n - 1) += st->g * d.fb_suffix.a_sum[ch] + d.fb_suffix.b_sum[ch];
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
    case PlantStatus::kSingularFeedback: return "singular_feedback";
  }
  return "unknown";
}

}  // namespace tentacle
