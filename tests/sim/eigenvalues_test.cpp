// Closed-loop eigenvalues of the paper's scenarios (spec §3.3, §8), two ways:
//  - the oracle: a method-of-lines matrix assembled here from the PDE (3.1), the tip condition (3.3) and the laws
//    (4.2) / (4.5), with the sensor weights integrated by the trapezoid rule: independent of the library's
//    operator and quadrature code;
//  - the library: the Jacobian of the compiled scenario's own closed loop (tentacle::compile + step, the law the
//    run applies), by differences of one RK4 step of a tiny dt (the loop is affine with gravity off, so the
//    difference is exact up to rounding), Richardson-extrapolated in dt.
// The library's spectrum must agree with the oracle's: the figures the README publishes are the library's
// (printed by these tests).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <string>
#include <vector>

#include "sim_test_util.hpp"

namespace {

constexpr double kPi = std::numbers::pi;

struct Arm {
  double I = 1e-3, EI = 0.1, b = 0.06, c = 0.085;
  int N = 96;
  double sa = 0.0;  // clamped start of the active part (a lock)
};

std::vector<double> sorted_real_parts(const Eigen::MatrixXd& M);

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
  return sorted_real_parts(M);
}

std::vector<double> sorted_real_parts(const Eigen::MatrixXd& M) {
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

// ---- the library's own closed loop

std::string exact(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// (Phi - I) / dt of one RK4 step of the compiled scenario (phase 0), channel ch, on the free nodes of its layout:
// states (w_f.., v_f..). Gravity off: the closed loop is affine, so the column difference is exact up to rounding.
Eigen::MatrixXd library_step_jacobian(const std::string& file, std::vector<std::string> ov, int ch, double dt) {
  const double T = 1024 * dt;  // dt a power of two: every duration below is an exact multiple
  ov.insert(ov.end(), {"integrator.scheme=rk4", "integrator.dt=" + exact(dt), "plant.gravity=off",
                       "phases[0].duration=" + exact(T), "output.sample_every=" + exact(T), "output.snapshots=[]"});
  using namespace tentacle;
  const Model m = compile(tentacle::testing::load_repo_scenario(file, ov));
  Data d = make_data(m);
  const PlantLayout& lay = m.plant.layouts[m.phases[0].layout];
  const int f = lay.first_free, n = lay.n_free();
  const auto W0 = d.plant.w, V0 = d.plant.v;
  const double eps = 1.0;  // the loop is affine: a large step keeps the rounding of the difference small
  const auto one_step = [&](int j) {
    d.plant.w = W0;
    d.plant.v = V0;
    if (j >= 0 && j < n) d.plant.w[ch](f + j) += eps;
    if (j >= n) d.plant.v[ch](f + j - n) += eps;
    EXPECT_EQ(step(m, d), RunStatus::kRunning) << d.message;
    Eigen::VectorXd y(2 * n);
    y << d.plant.w[ch].segment(f, n), d.plant.v[ch].segment(f, n);
    return y;
  };
  const Eigen::VectorXd y0 = one_step(-1);
  Eigen::MatrixXd J(2 * n, 2 * n);
  for (int j = 0; j < 2 * n; ++j) {
    J.col(j) = (one_step(j) - y0) / eps;
    J(j, j) -= 1.0;
  }
  return J / dt;
}

// the library's closed-loop matrix: Richardson extrapolation of (Phi - I) / dt in dt (error O(dt^2 |lambda|^3))
std::vector<double> library_real_parts(const std::string& file, const std::vector<std::string>& ov, int ch) {
  const double dt = std::ldexp(1.0, -30);  // 9.3e-10 s: |lambda dt| <= 0.035 for the stiffest mode of Problem B
  const Eigen::MatrixXd J1 = library_step_jacobian(file, ov, ch, dt);
  const Eigen::MatrixXd J2 = library_step_jacobian(file, ov, ch, dt / 2);
  return sorted_real_parts(2.0 * J2 - J1);
}

// The fastest Theorem 1 mode is set by the network's weight on the tip node. The oracle takes it by the trapezoid
// rule, ds/2 chi(l) = ds/2; the library integrates chi against the tip node's hat function exactly,
// int_0^ds cos(pi x / w) (1 - x / ds) dx = ds/2 (1 - (pi ds / w)^2 / 12 + ...): both second order, and the fastest
// eigenvalues differ by this ratio (0.6 % at N = 96).
double tip_weight_ratio(const Arm& a, double w) {
  const double x = kPi / (a.N * w);
  return 1.0 - x * x / 12.0;
}

void report(const char* what, const std::vector<double>& lib, const std::vector<double>& oracle) {
  std::cout << what << ": library slowest " << lib.back() << ", next " << *(lib.end() - 2) << ", fastest "
            << lib.front() << " 1/s (oracle " << oracle.back() << ", " << *(oracle.end() - 2) << ", "
            << oracle.front() << ")\n";
}

TEST(ClosedLoopEigenvalues, Sequence1) {
  const Arm a;
  double G = 0;
  const Eigen::VectorXd wsv = wsv_weights(a, {0.0, 0.5, 1.0}, 0.12012, G);
  const auto re = closed_loop_real_parts(a, G * 20.0 * wsv, G * 8.0 * wsv);
  EXPECT_NEAR(re.back() / -2.51, 1.0, 0.02);   // slowest
  EXPECT_NEAR(re.front() / -8049, 1.0, 0.02);  // fastest: -(b + k2 chi(l) G / ...) / I, spec: for every N
  // the library's closed loop of scenarios/paper/seq1.yaml agrees with the oracle (quadratures differ slightly)
  const auto lib = library_real_parts("scenarios/paper/seq1.yaml", {}, 0);
  report("Sequence 1", lib, re);
  ASSERT_EQ(lib.size(), re.size());
  EXPECT_NEAR(lib.back() / re.back(), 1.0, 5e-4);
  EXPECT_NEAR(lib.front() / re.front(), tip_weight_ratio(a, 0.12012), 5e-4);
  EXPECT_NEAR(lib.back() / -2.51, 1.0, 0.02);
  EXPECT_NEAR(lib.front() / -8000, 1.0, 1e-3);  // the library's figure (the trapezoid oracle: -8049)
}

TEST(ClosedLoopEigenvalues, Sequence2OnTheActiveSegment) {
  Arm a;
  a.sa = 0.5;
  double G = 0;
  const Eigen::VectorXd wsv = wsv_weights(a, {0.5, 1.0}, 0.12012, G);
  EXPECT_NEAR(G, 0.07647, 2e-4);
  const auto re = closed_loop_real_parts(a, G * 20.0 * wsv, G * 8.0 * wsv);
  EXPECT_NEAR(re.back() / -3.00, 1.0, 0.02);
  // the library: Sequence 1's law on the free segment 2 (segment 1 locked), the network over [0.5, 1]
  const auto lib = library_real_parts("scenarios/paper/seq1.yaml", {"phases[0].locked=[1]"}, 0);
  report("Sequence 2 (segment 1 locked)", lib, re);
  ASSERT_EQ(lib.size(), re.size());
  EXPECT_NEAR(lib.back() / re.back(), 1.0, 5e-4);
  EXPECT_NEAR(lib.front() / re.front(), tip_weight_ratio(a, 0.12012), 5e-4);
  EXPECT_NEAR(lib.back() / -3.00, 1.0, 0.02);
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
  // the library's closed loop of scenarios/paper/problem_b_coil.yaml, per channel (decoupled with gravity off)
  for (int ch = 0; ch < 2; ++ch) {
    const auto& oracle = ch == 0 ? th : q;
    const auto lib = library_real_parts("scenarios/paper/problem_b_coil.yaml", {}, ch);
    report(ch == 0 ? "Problem B theta" : "Problem B q", lib, oracle);
    ASSERT_EQ(lib.size(), oracle.size());
    for (int k : {0, 1}) EXPECT_NEAR(*(lib.end() - 1 - k) / *(oracle.end() - 1 - k), 1.0, 1e-3) << ch << " " << k;
    EXPECT_NEAR(lib.front() / oracle.front(), 1.0, 1e-3) << ch;
  }
}

}  // namespace
