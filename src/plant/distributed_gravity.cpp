// Gravity h(w) of (3.1) along the arm (see distributed_plant.hpp for the models).
#include "distributed_gravity.hpp"

#include <cmath>

namespace tentacle {

namespace {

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

}  // namespace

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

void compute_gravity(const DistributedModel& m, DistributedData& d) {
  gravity_into(m, d.w[0], d.w[1], d.h[0], d.h[1]);
  if (m.n_channels == 1) d.h[1].setZero();
}

}  // namespace tentacle
