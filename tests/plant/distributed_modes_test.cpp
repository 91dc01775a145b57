// Linear free modes of the distributed plant against the analytic clamped-free and neumann-free modes.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {
namespace {

struct ModeFit {
  double omega;  // undamped natural frequency, rad/s
  double decay;  // decay rate, 1/s
};

// Simulates a free mode (h off, tau = 0) and fits the sampled modal coordinate with the exact linear
// recurrence of a damped oscillation, x_{k+1} = a x_k + b x_{k-1}, a = 2 e^{-sh} cos(w_d h), b = -e^{-2sh}.
ModeFit measure_mode(BaseCondition base, int mode, int nodes, double b_damp, IntegratorScheme scheme, double dt) {
  PlantSpec p;
  p.base = base;
  p.gravity = GravityModel::kOff;
  p.nodes = nodes;
  p.theta.b = b_damp;
  p.initial.kind = InitialShapeSpec::Kind::kMode;
  p.initial.mode = mode;
  p.initial.amplitude = {1e-3, 0.0};
  IntegratorSpec integ;
  integ.scheme = scheme;
  integ.dt = dt;
  const DistributedModel m = compile_distributed(p, integ, {{}});
  DistributedData d = make_distributed_data(m);
  // the modal coordinate: trapezoid projection of w - w_r on the analytic mode shape
  const double l = p.length;
  Eigen::VectorXd phi(m.n_nodes), mu = Eigen::VectorXd::Constant(m.n_nodes, m.ds);
  mu(0) *= 0.5;
  mu(m.n_nodes - 1) *= 0.5;
  for (int i = 0; i < m.n_nodes; ++i)
    phi(i) = base == BaseCondition::kClamped ? std::sin((mode - 0.5) * std::numbers::pi * m.s(i) / l)
                                             : std::cos(mode * std::numbers::pi * m.s(i) / l);
  const int sample_every = 10, n_samples = 600;
  std::vector<double> x;
  BoundaryTorque u;
  for (int k = 0; k < n_samples * sample_every; ++k) {
    if (k % sample_every == 0)
      x.push_back((mu.array() * phi.array() * (d.w[0].array() - std::numbers::pi / 2)).sum());
    EXPECT_EQ(step_distributed(m, d, u), PlantStatus::kOk);
  }
  Eigen::MatrixXd A(x.size() - 2, 2);
  Eigen::VectorXd y(x.size() - 2);
  for (std::size_t k = 1; k + 1 < x.size(); ++k) {
    A(k - 1, 0) = x[k];
    A(k - 1, 1) = x[k - 1];
    y(k - 1) = x[k + 1];
  }
  const Eigen::Vector2d ab = A.colPivHouseholderQr().solve(y);
  const double h = sample_every * dt;
  const double decay = -std::log(-ab(1)) / (2 * h);
  const double wd = std::acos(ab(0) / (2 * std::exp(-decay * h))) / h;
  return {std::sqrt(wd * wd + decay * decay), decay};
}

double analytic_omega(BaseCondition base, int mode) {
  const ChannelParams cp;
  const double k = base == BaseCondition::kClamped ? (mode - 0.5) * std::numbers::pi : mode * std::numbers::pi;
  return std::sqrt((cp.EI * k * k - cp.c) / cp.I_rho);
}

TEST(DistributedModes, ClampedFreeFrequenciesAndDecayWithinTenthPercentAtN96) {
  const double b = 0.004;  // decay b / (2 I_rho) = 2 1/s, light enough to keep every mode underdamped
  for (int n : {1, 2, 3}) {
    const ModeFit fit = measure_mode(BaseCondition::kClamped, n, 96, b, IntegratorScheme::kArs222, 2e-5);
    const double w_exact = analytic_omega(BaseCondition::kClamped, n);
    EXPECT_NEAR(fit.omega / w_exact, 1.0, 1e-3) << "mode " << n;
    EXPECT_NEAR(fit.decay / (b / (2 * 1e-3)), 1.0, 1e-3) << "mode " << n;
  }
}

TEST(DistributedModes, Sbdf2ClampedFreeFrequenciesAndDecayWithinTenthPercentAtN96) {
  const double b = 0.004;
  for (int n : {1, 2, 3}) {
    const ModeFit fit = measure_mode(BaseCondition::kClamped, n, 96, b, IntegratorScheme::kSbdf2, 2e-5);
    EXPECT_NEAR(fit.omega / analytic_omega(BaseCondition::kClamped, n), 1.0, 1e-3) << "mode " << n;
    EXPECT_NEAR(fit.decay / (b / (2 * 1e-3)), 1.0, 1e-3) << "mode " << n;
  }
}

TEST(DistributedModes, Sbdf2NeumannFreeFrequenciesWithinTenthPercentAtN96) {
  for (int n : {1, 2}) {
    const ModeFit fit = measure_mode(BaseCondition::kNeumann, n, 96, 0.004, IntegratorScheme::kSbdf2, 2e-5);
    EXPECT_NEAR(fit.omega / analytic_omega(BaseCondition::kNeumann, n), 1.0, 1e-3) << "mode " << n;
  }
}

TEST(DistributedModes, NeumannFreeFrequenciesWithinTenthPercentAtN96) {
  for (int n : {1, 2}) {
    const ModeFit fit = measure_mode(BaseCondition::kNeumann, n, 96, 0.004, IntegratorScheme::kArs222, 2e-5);
    EXPECT_NEAR(fit.omega / analytic_omega(BaseCondition::kNeumann, n), 1.0, 1e-3) << "mode " << n;
  }
}

TEST(DistributedModes, SpatialConvergenceIsSecondOrder) {
  // frequency error of mode 3 at N = 24, 48, 96: the ratio of successive errors tends to 4
  double err[3];
  int idx = 0;
  for (int N : {24, 48, 96}) {
    const ModeFit fit = measure_mode(BaseCondition::kClamped, 3, N, 0.004, IntegratorScheme::kArs222, 1e-5);
    err[idx++] = std::abs(fit.omega - analytic_omega(BaseCondition::kClamped, 3));
  }
  const double order1 = std::log2(err[0] / err[1]), order2 = std::log2(err[1] / err[2]);
  EXPECT_NEAR(order1, 2.0, 0.15);
  EXPECT_NEAR(order2, 2.0, 0.15);
}

TEST(DistributedModes, Sbdf2AgreesWithRk4) {
  const ModeFit a = measure_mode(BaseCondition::kClamped, 2, 48, 0.004, IntegratorScheme::kSbdf2, 2e-5);
  const ModeFit r = measure_mode(BaseCondition::kClamped, 2, 48, 0.004, IntegratorScheme::kRk4, 2e-5);
  EXPECT_NEAR(a.omega / r.omega, 1.0, 1e-5);
  EXPECT_NEAR(a.decay / r.decay, 1.0, 1e-4);
}

TEST(DistributedModes, Rk4AgreesWithArs222) {
  const ModeFit a = measure_mode(BaseCondition::kClamped, 2, 48, 0.004, IntegratorScheme::kArs222, 2e-5);
  const ModeFit r = measure_mode(BaseCondition::kClamped, 2, 48, 0.004, IntegratorScheme::kRk4, 2e-5);
  EXPECT_NEAR(a.omega / r.omega, 1.0, 1e-5);
  EXPECT_NEAR(a.decay / r.decay, 1.0, 1e-4);
}

}  // namespace
}  // namespace tentacle
