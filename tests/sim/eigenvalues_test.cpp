// Closed-loop eigenvalues of the paper's scenarios (spec §3.3, §8), from a method-of-lines matrix assembled here
// from the PDE (3.1), the tip condition (3.3) and the laws (4.2) / (4.5), with the sensor weights integrated by
// the trapezoid rule: independent of the library's operator and quadrature code.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace {

constexpr double kPi = std::numbers::pi;

struct Arm {
  double I = 1e-3, EI = 0.1, b = 0.06, c = 0.085;
  int N = 96;
  double sa = 0.0;  // clamped start of the active part (a lock)
};

// states (w_1..w_n, v_1..v_n) of the free nodes; tau = -gw . w - gv . v (+ constants)
std::vector<double> closed_loop_real_parts(const Arm& a, const Eigen::VectorXd& gw, const Eigen::VectorXd& gv) {
  const double ds = 1.0 / a.N;
  const int first = static_cast<int>(std::lround(a.sa / ds)) + 1, n = a.N - first + 1;
  const double e = a.EI / (a.I * ds * ds);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(2 * n, 2 * n);
  M.topRightCorner(n, n).setIdentity();
  for (int k = 0; k < n; ++k) {
    M(n + k, k) = -2 * e + a.c / a.I;
    if (k > 0) M(n + k, k - 1) = e;
    if (k + 1 < n) M(n + k, k + 1) = e;
    M(n + k, n + k) = -a.b / a.I;
  }
  M(2 * n - 1, n - 2) = 2 * e;  // ghost node: w_{N+1} = w_{N-1} + 2 ds tau / EI
  const double tip = 2.0 / (a.I * ds);
  for (int k = 0; k < n; ++k) {
    M(2 * n - 1, k) -= tip * gw(first + k);
    M(2 * n - 1, n + k) -= tip * gv(first + k);
  }
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  std::vector<double> re;
  for (int i = 0; i < es.eigenvalues().size(); ++i) re.push_back(es.eigenvalues()(i).real());
  std::sort(re.begin(), re.end());
  return re;
}

// WSV functional by the trapezoid rule of chi at the nodes, on [sa, 1]
Eigen::VectorXd wsv_weights(const Arm& a, const std::vector<double>& xi, double w, double& G) {
  const double ds = 1.0 / a.N;
  Eigen::VectorXd c = Eigen::VectorXd::Zero(a.N + 1);
  for (int i = 0; i <= a.N; ++i) {
    const double s = i * ds;
    if (s < a.sa - 1e-12) continue;
    const double mu = (std::abs(s - a.sa) < 1e-12 || i == a.N) ? ds / 2 : ds;
    for (double x : xi)
      if (std::abs(s - x) <= w / 2) c(i) += mu * std::cos(kPi * (s - x) / w);
  }
  const double chi_bar = c.sum();
  G = chi_bar / 1.0;  // chi(l) = 1
  return c / chi_bar;
}

TEST(ClosedLoopEigenvalues, Sequence1) {
  const Arm a;
  double G = 0;
  const Eigen::VectorXd wsv = wsv_weights(a, {0.0, 0.5, 1.0}, 0.12012, G);
  const auto re = closed_loop_real_parts(a, G * 20.0 * wsv, G * 8.0 * wsv);
  EXPECT_NEAR(re.back() / -2.51, 1.0, 0.02);   // slowest
  EXPECT_NEAR(re.front() / -8049, 1.0, 0.02);  // fastest: -(b + k2 chi(l) G / ...) / I, spec: for every N
}

TEST(ClosedLoopEigenvalues, Sequence2OnTheActiveSegment) {
  Arm a;
  a.sa = 0.5;
  double G = 0;
  const Eigen::VectorXd wsv = wsv_weights(a, {0.5, 1.0}, 0.12012, G);
  EXPECT_NEAR(G, 0.07647, 2e-4);
  const auto re = closed_loop_real_parts(a, G * 20.0 * wsv, G * 8.0 * wsv);
  EXPECT_NEAR(re.back() / -3.00, 1.0, 0.02);
}

TEST(ClosedLoopEigenvalues, ProblemBTipCurvatureFeedback) {
  const Arm a;
  const double Ls = 1.0 / 24, ds = 1.0 / a.N;
  Eigen::VectorXd P = Eigen::VectorXd::Zero(a.N + 1);
  P(a.N) += 1 / Ls;
  P(static_cast<int>(std::lround((1.0 - Ls) / ds))) -= 1 / Ls;  // l - L_s = node 92 exactly
  const auto th = closed_loop_real_parts(a, 25.0 * P, 8.0 * P);
  const auto q = closed_loop_real_parts(a, 15.0 * P, 4.0 * P);
  EXPECT_NEAR(th.back() / -3.01, 1.0, 0.02);
  EXPECT_NEAR(q.back() / -3.02, 1.0, 0.02);
  // the next ones: the rates at which the tip error decays (reference_test.cpp), near the reduced model's
  // -3.11 (theta) and -3.71 (q) of (3.47)
  EXPECT_NEAR(*(th.end() - 2) / -3.157, 1.0, 0.01);
  EXPECT_NEAR(*(q.end() - 2) / -3.783, 1.0, 0.01);
  // the stiffness the integrator faces: about -3.7e7 1/s at N = 96 (spec §3.3)
  EXPECT_NEAR(th.front() / -3.7e7, 1.0, 0.02);
}

}  // namespace
