// The decay certificate on trajectories: integrate the reduced closed loop with an admissible
// perturbation |Delta h| <= M (|x| + |x'|) by RK4 and check V(t) <= V(0) exp(-2 gamma t), V = z^T P z / 2.
//
// Why 2 gamma: the corrected conditions give V' <= -|z|^T Q |z| <= -lambda_min(Q) |z|^2, and
// |z|^2 >= z^T P z / lambda_max(P) = 2 V / lambda_max(P), so V' <= -2 gamma V (spec §7: (A2.9) drops the 2).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tentacle/control/gain_certificate.hpp"

namespace tentacle {
namespace {

enum class Perturbation { kNone, kSine, kWorst, kNegativeDamping };

struct Loop {
  double m, d, k;  // m x'' + d x' + k x = -Delta h
};

struct Trajectory {
  double worst_ratio = 1.0;   // max of V(t) / (V(0) exp(-rate t))
  double max_excess = -1e300;  // max of (V' + |z|^T Q |z|) / |z|^2: <= 0 is the pointwise claim V' <= -|z|^T Q |z|
  double min_gap = 1e300;      // min of -(V' + |z|^T Q |z|) / |z|^2 (0: the claim is attained)
};

Trajectory simulate(const Loop& L, double M, const Eigen::Matrix2d& P, const Eigen::Matrix2d& Q, double alpha,
                    Perturbation kind, double v0, double x0, double rate, double T, double dt) {
  auto dh = [&](double t, double x, double v) {
    const double bound = M * (std::abs(x) + std::abs(v));
    switch (kind) {
      case Perturbation::kNone: return 0.0;
      case Perturbation::kSine: return bound * std::sin(2.0 * M_PI * 5.0 * t + 0.3);
      // Maximises V' = ... - (x' + alpha x) Delta h (smoothed sign, |tanh| <= 1 keeps it admissible).
      case Perturbation::kWorst: return -bound * std::tanh((v + alpha * x) / 1e-4);
      case Perturbation::kNegativeDamping: return -M * v;
    }
    return 0.0;
  };
  auto acc = [&](double t, double x, double v) { return (-L.d * v - L.k * x - dh(t, x, v)) / L.m; };
  auto V = [&](double x, double v) { return 0.5 * (P(0, 0) * v * v + 2.0 * P(0, 1) * v * x + P(1, 1) * x * x); };
  double x = x0, v = v0, t = 0.0;
  Trajectory out;
  const double V0 = V(x, v);
  const int n = static_cast<int>(std::lround(T / dt));
  for (int i = 0; i < n; ++i) {
    // Pointwise: V' = z^T P z' along the ODE, against -|z|^T Q |z|, z = (x', x).
    const double a = acc(t, x, v), ax = std::abs(x), av = std::abs(v), z2 = x * x + v * v;
    const double Vdot = P(0, 0) * v * a + P(0, 1) * (a * x + v * v) + P(1, 1) * x * v;
    const double bound = -(Q(0, 0) * av * av + 2.0 * Q(0, 1) * av * ax + Q(1, 1) * ax * ax);
    if (z2 > 1e-200) {
      out.max_excess = std::max(out.max_excess, (Vdot - bound) / z2);
      out.min_gap = std::min(out.min_gap, (bound - Vdot) / z2);
    }
    const double k1x = v, k1v = acc(t, x, v);
    const double k2x = v + 0.5 * dt * k1v, k2v = acc(t + 0.5 * dt, x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const double k3x = v + 0.5 * dt * k2v, k3v = acc(t + 0.5 * dt, x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const double k4x = v + dt * k3v, k4v = acc(t + dt, x + dt * k3x, v + dt * k3v);
    x += dt / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += dt / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += dt;
    out.worst_ratio = std::max(out.worst_ratio, V(x, v) / (V0 * std::exp(-rate * t)));
    if (!std::isfinite(out.worst_ratio)) return out;
  }
  return out;
}

CertificateChannel paper(double k1, double k2, double M) {
  CertificateChannel ch;
  ch.k1 = k1;
  ch.k2 = k2;
  ch.M = M;
  return ch;  // defaults: Section 5 plant, Lambda = 684, l = 1, sigma_C = +1
}

void expect_certificate_on_trajectories(CertificateVariant v, const CertificateChannel& ch, const Loop& L) {
  const CertificateReport r = certify(v, ch);
  ASSERT_TRUE(r.holds());
  const CertificatePoint& p = r.scan.at;
  ASSERT_TRUE(p.gamma.has_value());
  const double gamma = *p.gamma;
  const std::vector<std::pair<double, double>> starts{{0.0, 1.0}, {1.0, 0.0}, {-20.0, 1.0}, {5.0, -0.3}};
  for (Perturbation kind : {Perturbation::kNone, Perturbation::kSine, Perturbation::kWorst}) {
    for (auto [v0, x0] : starts) {
      const Trajectory tr = simulate(L, ch.M, p.P, *p.Q, p.alpha, kind, v0, x0, 2.0 * gamma, 2.0, 1e-5);
      EXPECT_LE(tr.worst_ratio, 1.0 + 1e-9) << "perturbation " << static_cast<int>(kind) << " z0 = (" << v0 << ", " << x0 << ")";
      EXPECT_LE(tr.max_excess, 1e-9) << "perturbation " << static_cast<int>(kind) << " z0 = (" << v0 << ", " << x0 << ")";
      // Tightness: the worst admissible Delta h attains V' = -|z|^T Q |z| where x = 0 or x' = 0, so the
      // corrected M terms are exactly the worst case, not merely conservative.
      if (kind == Perturbation::kWorst && (v0 == 0.0 || x0 == 0.0)) EXPECT_LE(tr.min_gap, 1e-9);
    }
  }
}

TEST(CertificateLyapunov, Theorem1CorrectedBoundHoldsUnderAdmissiblePerturbations) {
  const double S = 0.1 * 684.0 - 0.085;
  // k2 = 30, M = 10 (spec §7.5) and the paper gains at M = 1.
  expect_certificate_on_trajectories(CertificateVariant::kTheorem1Corrected, paper(20, 30, 10),
                                     Loop{1e-3, 0.06 + 30, S + 20});
  expect_certificate_on_trajectories(CertificateVariant::kTheorem1Corrected, paper(20, 8, 1), Loop{1e-3, 0.06 + 8, S + 20});
}

TEST(CertificateLyapunov, Theorem2CorrectedBoundHoldsUnderAdmissiblePerturbations) {
  // m = l^2 I_rho / 2, d_c = l^2 b / 2 + K2, k_c = K1 - l^2 c / 2 (spec §6.2).
  expect_certificate_on_trajectories(CertificateVariant::kTheorem2Corrected, paper(25, 8, 2),
                                     Loop{0.5e-3, 0.03 + 8, 25 - 0.0425});
  expect_certificate_on_trajectories(CertificateVariant::kTheorem2Corrected, paper(15, 4, 1),
                                     Loop{0.5e-3, 0.03 + 4, 15 - 0.0425});
}

TEST(CertificateLyapunov, PrintedTheorem1IsNotConservative) {
  // The printed conditions hold at k2 = 8, M = 10 (spec §7.5), yet Delta h = -M x' is admissible and makes
  // the damping b + k2 - M = -1.94 negative: the closed loop is unstable (spec §7.1, wrong M direction).
  const CertificateReport r = certify(CertificateVariant::kTheorem1Printed, paper(20, 8, 10));
  ASSERT_TRUE(r.holds());
  const double S = 0.1 * 684.0 - 0.085, m = 1e-3, d = 0.06 + 8 - 10, k = S + 20;
  const double disc = d * d - 4 * m * k;
  ASSERT_GT(disc, 0.0);
  EXPECT_GT((-d + std::sqrt(disc)) / (2 * m), 1800.0);  // the unstable pole, 1/s
  // The harness catches it: even the paper's weaker claim V' <= -gamma V is violated within 20 ms.
  const CertificatePoint& p = r.scan.at;
  const Trajectory tr = simulate(Loop{m, 0.06 + 8, k}, 10.0, p.P, *p.Q, p.alpha, Perturbation::kNegativeDamping, 0.0,
                                 1.0, *p.gamma, 0.02, 1e-6);
  EXPECT_GT(tr.worst_ratio, 1e3);
  // And the printed Q (A2.8) is exceeded pointwise: V' > -|z|^T Q |z| somewhere.
  EXPECT_GT(tr.max_excess, 1.0);
}

}  // namespace
}  // namespace tentacle
