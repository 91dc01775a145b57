// Gravity h(w) of (3.1) along the arm (see distributed_plant.hpp for the models).
#include "distributed_gravity.hpp"

#include "tentacle/plant/loads.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace tentacle {

namespace {

// ((-1)^j / (2j)!, (-1)^j / (2j+1)!): the Taylor coefficients of cos d and sin d / d in powers of d^2, paired
// so that one packed (2-lane) Horner scheme evaluates both polynomials
constexpr double kCosSinC[][2] = {{1.0, 1.0},
                                  {-1.0 / 2, -1.0 / 6},
                                  {1.0 / 24, 1.0 / 120},
                                  {-1.0 / 720, -1.0 / 5040},
                                  {1.0 / 40320, 1.0 / 362880},
                                  {-1.0 / 3628800, -1.0 / 39916800},
                                  {1.0 / 479001600, 1.0 / 6227020800}};
// the largest |d| for which the degree-2K truncation of cos d (first omitted term d^(2K+2) / (2K+2)!, sin's
// is smaller) stays below 2^-55 = 2.8e-17, by K
constexpr double kMaxStep[] = {0.0, 0.0, 0.0, 0.0323, 0.100, 0.2207, 0.397};

// cos and sin of the node angles in order, by rotation: with d = w_i - w_{i-1},
//   (c, s) <- (c cos d - s sin d, s cos d + c sin d),
// cos d and sin d from their Taylor polynomials of degree 2K and 2K + 1 (a few flops instead of a libm call).
// K is chosen per call from max |d| (with_walk), so the loop has no branch; the truncation is below 3e-17 per
// node and the round-off grows like i eps (1e-14 at 100 nodes), far below the discretisation error.
template <int K>
struct TaylorWalk {
  double c, s;
  explicit TaylorWalk(double w0) : c(std::cos(w0)), s(std::sin(w0)) {}
  void next(double prev, double cur) {
    const double d = cur - prev, d2 = d * d;
    Eigen::Array2d p(kCosSinC[K][0], kCosSinC[K][1]);  // (cos d, sin d / d), Horner in d^2 (K is a constant)
    for (int j = K - 1; j >= 0; --j) p = p * d2 + Eigen::Array2d(kCosSinC[j][0], kCosSinC[j][1]);
    const double cd = p[0], sd = d * p[1];
    const double cn = c * cd - s * sd;
    s = s * cd + c * sd;
    c = cn;
  }
};

// the fallback for steps above 0.397 rad (a kinked shape, a transient, a diverging run): libm per node
struct LibmWalk {
  double c, s;
  explicit LibmWalk(double w0) : c(std::cos(w0)), s(std::sin(w0)) {}
  void next(double, double cur) {
    c = std::cos(cur);
    s = std::sin(cur);
  }
};

double max_step(const Eigen::VectorXd& w) {
  const Eigen::Index n = w.size();
  return n < 2 ? 0.0 : (w.tail(n - 1) - w.head(n - 1)).cwiseAbs().maxCoeff();  // a NaN propagates through any walk
}

// calls f(std::type_identity<Walk>{}) with the cheapest walk that is exact for steps up to dmax
template <class F>
void with_walk(double dmax, F&& f) {
  if (dmax <= kMaxStep[3]) f(std::type_identity<TaylorWalk<3>>{});
  else if (dmax <= kMaxStep[4]) f(std::type_identity<TaylorWalk<4>>{});
  else if (dmax <= kMaxStep[5]) f(std::type_identity<TaylorWalk<5>>{});
  else if (dmax <= kMaxStep[6]) f(std::type_identity<TaylorWalk<6>>{});
  else f(std::type_identity<LibmWalk>{});  // also NaN: propagates
}

// paper model, planar (q = pi/2): h(s_i) = k int_0^s_i cos(theta) ds by the trapezoid rule
template <class Walk>
void planar_paper(const Eigen::VectorXd& wt, double k, double half, Eigen::VectorXd& ht) {
  Walk walk(wt(0));
  const double kh = k * half;
  double acc = 0.0, prev = walk.c;
  ht(0) = 0.0;
  for (Eigen::Index i = 1; i < wt.size(); ++i) {
    walk.next(wt(i - 1), wt(i));
    acc += kh * (prev + walk.c);
    prev = walk.c;
    ht(i) = acc;
  }
}

// paper model, 3-D: h_theta = k int cos(theta) sin(q) ds, h_q = k int sin(theta) cos(q) ds (two walks)
template <class Walk>
void spatial_paper(const Eigen::VectorXd& wt, const Eigen::VectorXd& wq, double k, double half, Eigen::VectorXd& ht,
                   Eigen::VectorXd& hq) {
  Walk a(wt(0)), b(wq(0));
  const double kh = k * half;
  double acc_t = 0.0, acc_q = 0.0, prev_t = a.c * b.s, prev_q = a.s * b.c;
  ht(0) = 0.0;
  hq(0) = 0.0;
  for (Eigen::Index i = 1; i < wt.size(); ++i) {
    a.next(wt(i - 1), wt(i));
    b.next(wq(i - 1), wq(i));
    const double ft = a.c * b.s, fq = a.s * b.c;
    acc_t += kh * (prev_t + ft);
    acc_q += kh * (prev_q + fq);
    prev_t = ft;
    prev_q = fq;
    ht(i) = acc_t;
    hq(i) = acc_q;
  }
}

// physical model: h = -rho_b g (l - s) (cos th sin q, sin th cos q); planar: q = pi/2
template <class Walk>
void physical(const DistributedModel& m, const Eigen::VectorXd& wt, const Eigen::VectorXd& wq, Eigen::VectorXd& ht,
              Eigen::VectorXd& hq) {
  const double k = m.spec.rho_b * m.spec.g, l = m.spec.length;
  const Eigen::Index n = wt.size();
  Walk a(wt(0));
  if (m.n_channels == 1) {
    ht(0) = -k * l * a.c;
    for (Eigen::Index i = 1; i < n; ++i) {
      a.next(wt(i - 1), wt(i));
      ht(i) = -k * (l - m.s(i)) * a.c;
    }
    return;
  }
  Walk b(wq(0));
  ht(0) = -k * l * a.c * b.s;
  hq(0) = -k * l * a.s * b.c;
  for (Eigen::Index i = 1; i < n; ++i) {
    a.next(wt(i - 1), wt(i));
    b.next(wq(i - 1), wq(i));
    const double arm = -k * (l - m.s(i));
    ht(i) = arm * a.c * b.s;
    hq(i) = arm * a.s * b.c;
  }
}

}  // namespace

namespace {

// the rigid locked suffix's weight as a torque on the last free node (physical gravity), trapezoid rule
void add_suffix_weight(const DistributedModel& m, const PlantLayout& lay, const Eigen::VectorXd& wt,
                       const Eigen::VectorXd& wq, Eigen::VectorXd& ht, Eigen::VectorXd& hq) {
  const int L = lay.last_free, n = m.n_nodes;
  const bool planar = m.n_channels == 1;
  const double k = m.spec.rho_b * m.spec.g, ds = m.ds;
  double dzt = 0.0, dzq = 0.0, qt = 0.0, qq = 0.0;  // dz/d shift at s, and their integrals
  double ft_prev = std::cos(wt(L)) * (planar ? 1.0 : std::sin(wq(L)));
  double fq_prev = planar ? 0.0 : std::sin(wt(L)) * std::cos(wq(L));
  for (int i = L + 1; i < n; ++i) {
    const double ft = std::cos(wt(i)) * (planar ? 1.0 : std::sin(wq(i)));
    const double fq = planar ? 0.0 : std::sin(wt(i)) * std::cos(wq(i));
    const double dzt_new = dzt + 0.5 * ds * (ft_prev + ft), dzq_new = dzq + 0.5 * ds * (fq_prev + fq);
    qt += 0.5 * ds * (dzt + dzt_new);
    qq += 0.5 * ds * (dzq + dzq_new);
    dzt = dzt_new;
    dzq = dzq_new;
    ft_prev = ft;
    fq_prev = fq;
  }
  ht(L) += 2.0 / ds * (-k * qt);
  if (!planar) hq(L) += 2.0 / ds * (-k * qq);
}

}  // namespace

namespace {

// h_ch(s_i) += R_i . dt/d omega_ch(s_i) (t of (2.2), R_i the resultant of the loads beyond node i, plus the live
// tip force `tip`, which lies beyond every node); a locked distal suffix passes its loads to the last free node like
// add_suffix_weight.
void add_loads(const DistributedModel& m, const PlantLayout& lay, const Eigen::Vector3d& tip, const Eigen::VectorXd& wt,
               const Eigen::VectorXd& wq, Eigen::VectorXd& ht, Eigen::VectorXd& hq) {
  const bool planar = m.n_channels == 1;
  const int n = m.n_nodes;
  const auto& R = m.load_resultant;
  const bool has_R = R.cols() > 0, has_tip = tip.squaredNorm() > 0.0;
  auto at = [&](int i, double& ft, double& fq) {
    const double ct = std::cos(wt(i)), st = std::sin(wt(i));
    const double sq = planar ? 1.0 : std::sin(wq(i)), cq = planar ? 0.0 : std::cos(wq(i));
    // the tip force is added only when there is one: without it, R_i as it is (the scenario's loads bit for bit,
    // signed zeros included)
    Eigen::Vector3d r = has_R ? Eigen::Vector3d(R.col(i)) : tip;
    if (has_R && has_tip) r += tip;
    ft = sq * (r(2) * ct - r(0) * st);                            // R . (-sin th sin q, 0, cos th sin q)
    fq = planar ? 0.0 : cq * (r(0) * ct + r(2) * st) - r(1) * sq;  // R . (cos th cos q, -sin q, sin th cos q)
  };
  for (int i = 0; i < n; ++i) {
    double ft, fq;
    at(i, ft, fq);
    ht(i) += ft;
    if (!planar) hq(i) += fq;
  }
  if (lay.all_locked || lay.last_free >= n - 1) return;
  // Q = int_{s_L}^{l} R . dt/d omega ds (trapezoid): the suffix turns rigidly with the last free node
  const int L = lay.last_free;
  double qt = 0.0, qq = 0.0;
  for (int i = L; i < n; ++i) {
    double ft, fq;
    at(i, ft, fq);
    const double wgt = (i == L || i == n - 1) ? 0.5 * m.ds : m.ds;
    qt += wgt * ft;
    qq += wgt * fq;
  }
  ht(L) += 2.0 / m.ds * qt;
  if (!planar) hq(L) += 2.0 / m.ds * qq;
}

}  // namespace

void gravity_into(const DistributedModel& m, int layout, const Eigen::Vector3d& tip_force, const Eigen::VectorXd& wt,
                  const Eigen::VectorXd& wq, Eigen::VectorXd& ht, Eigen::VectorXd& hq) {
  const auto& p = m.spec;
  const PlantLayout& layout_ref = m.layouts[static_cast<std::size_t>(layout)];
  const bool loaded = m.load_resultant.cols() > 0 || tip_force.squaredNorm() > 0.0;
  if (p.gravity == GravityModel::kOff || m.gravity_in_loads) {
    ht.setZero();
    hq.setZero();
    if (loaded) add_loads(m, layout_ref, tip_force, wt, wq, ht, hq);
    return;
  }
  const bool planar = m.n_channels == 1;
  const double dmax = planar ? max_step(wt) : std::max(max_step(wt), max_step(wq));
  const double k = p.rho_b * p.g * p.area, half = 0.5 * m.ds;
  with_walk(dmax, [&](auto walk) {
    using Walk = typename decltype(walk)::type;
    if (p.gravity == GravityModel::kPhysical) physical<Walk>(m, wt, wq, ht, hq);
    else if (planar) planar_paper<Walk>(wt, k, half, ht);
    else spatial_paper<Walk>(wt, wq, k, half, ht, hq);
  });
  const PlantLayout& lay = m.layouts[static_cast<std::size_t>(layout)];
  if (p.gravity == GravityModel::kPhysical && !lay.all_locked && lay.last_free < m.n_nodes - 1)
    add_suffix_weight(m, lay, wt, wq, ht, hq);
  if (loaded) add_loads(m, lay, tip_force, wt, wq, ht, hq);
}

void set_distributed_loads(DistributedModel& m, const std::vector<ArmLoad>& loads) {
  const Eigen::Matrix3d rb = rotation_from_vector(m.spec.base_pose.rotation);
  const auto& bp = m.spec.base_pose.position;
  m.base_rotation = rb;
  m.base_position = Eigen::Vector3d(bp.at(0), bp.at(1), bp.at(2));
  const bool rotated = !rb.isIdentity(0.0);
  m.gravity_in_loads = rotated && m.spec.gravity == GravityModel::kPhysical;
  if (loads.empty() && !m.gravity_in_loads) return;
  const int n = m.n_nodes;
  const double ds = m.ds, l = m.spec.length;
  m.load_resultant = Eigen::Matrix3Xd::Zero(3, n);
  // trapezoid weight of node i in the free-end sense (mu_0 = mu_N = ds / 2)
  auto mu = [&](int i) { return (i == 0 || i == n - 1) ? 0.5 * ds : ds; };
  for (const ArmLoad& a : loads) {
    const Eigen::Vector3d f = rb.transpose() * a.force;
    if (a.distributed) {
      // continuous resultant int_{max(s_i, a)}^{b} f ds (as the physical weight)
      for (int i = 0; i < n; ++i) m.load_resultant.col(i) += f * std::max(0.0, a.s_end - std::max(m.s(i), a.s_begin));
      continue;
    }
    // point at sigma: r(sigma) on the trapezoid backbone between nodes j and j + 1 moves with
    // omega_i by c_i dt_i: c_i = mu_i (i < j), ds / 2 + delta / 2 (i = j), delta / 2 (i = j + 1)
    const int j = std::min(static_cast<int>(std::floor(a.s_begin / ds)), n - 2);
    const double delta = a.s_begin - m.s(j);
    for (int i = 0; i < j; ++i) m.load_resultant.col(i) += f;
    m.load_resultant.col(j) += f * ((0.5 * ds + 0.5 * delta) / mu(j));
    m.load_resultant.col(j + 1) += f * (0.5 * delta / mu(j + 1));
  }
  if (m.gravity_in_loads) {
    const Eigen::Vector3d g = rb.transpose() * Eigen::Vector3d(0.0, 0.0, -m.spec.g) * m.spec.rho_b;
    for (int i = 0; i < n; ++i) m.load_resultant.col(i) += g * (l - m.s(i));
  }
}

void compute_gravity(const DistributedModel& m, DistributedData& d) {
  gravity_into(m, d.layout, d.tip_force, d.w[0], d.w[1], d.h[0], d.h[1]);
  if (m.n_channels == 1) d.h[1].setZero();
}

}  // namespace tentacle
