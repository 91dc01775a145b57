// Statics under a tip couple (discrete midpoint arc, second-order convergence to the continuum arc) and small free
// vibrations against the eigenfrequencies of independently assembled linearised M and K.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "reference.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

// Settles the arm under a constant tip couple tau (no gravity) and returns the data.
ChainData settle_under_couple(const ChainModel& m, double tau, double seconds) {
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  u.torque = {tau, 0.0};
  for (int i = 0; i < static_cast<int>(seconds / 0.01); ++i) EXPECT_EQ(chain_step(m, d, 0.01, u), ChainStatus::kOk);
  return d;
}

ChainSpec static_spec(int links) {
  ChainSpec s;
  s.links = links;
  s.gap = 0.25 / links;  // a quarter spacing, so that fine chains stay valid
  s.actuator = ChainActuator::kTipCouple;
  s.joint_damping = 2.0;
  s.drag = 0.5;
  s.integrator.theta = 1.0;  // strongly damped stepping: we want the equilibrium, fast
  s.integrator.max_substep = 0.01;
  return s;
}

ChainGeometry no_gravity(int links) {
  ChainGeometry g;
  g.gravity.setZero();
  g.segments = {0.5, 1.0};
  if (links % 2 != 0) g.segments = {1.0};
  return g;
}

}  // namespace

TEST(ChainStatics, TipCoupleGivesTheDiscreteMidpointArc) {
  // joint_springs = continuum: the clamp joint has 2 EI / d, the others EI / d, so a tip couple turns
  // joint 0 by alpha / 2 and every other joint by alpha; vertebra i points at the continuum angle of
  // its centre, (i + 1/2) alpha.
  const int n = 24;
  const double tau = 1.5, EI = 1.5, d = 1.0 / n, k = EI / d, alpha = tau / k;
  const ChainModel m = compile_chain(static_spec(n), no_gravity(n));
  const ChainData data = settle_under_couple(m, tau, 30.0);
  EXPECT_NEAR(data.q(0), alpha / 2, 1e-9 * alpha);
  for (int j = 1; j < n; ++j) EXPECT_NEAR(data.q(j), alpha, 1e-9 * alpha) << "joint " << j;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int j = 0; j < n; ++j) {
    const double a = (j + 0.5) * alpha;
    EXPECT_NEAR((data.joint_positions[j] - p).norm(), 0.0, 1e-9) << "joint " << j;
    EXPECT_NEAR(data.vertebrae[j].theta, M_PI / 2 + a, 1e-9);
    p += d * Eigen::Vector3d(-std::sin(a), 0, std::cos(a));
  }
  EXPECT_NEAR((data.joint_positions[n] - p).norm(), 0.0, 1e-9);
}

TEST(ChainStatics, GivenSpringsTipCoupleGivesEqualJointAnglesAndTheDiscreteArc) {
  // joint_springs = given with k = EI / d on every joint (the clamp joint included): N equal angles.
  const int n = 24;
  const double tau = 1.5, EI = 1.5, d = 1.0 / n, k = EI / d, alpha = tau / k;
  ChainSpec s = static_spec(n);
  s.joint_springs = ChainJointSprings::kGiven;
  s.joint_stiffness = k;
  const ChainModel m = compile_chain(s, no_gravity(n));
  const ChainData data = settle_under_couple(m, tau, 30.0);
  for (int j = 0; j < n; ++j) EXPECT_NEAR(data.q(j), alpha, 1e-9 * alpha) << "joint " << j;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int j = 0; j < n; ++j) {
    EXPECT_NEAR((data.joint_positions[j] - p).norm(), 0.0, 1e-9) << "joint " << j;
    EXPECT_NEAR(data.vertebrae[j].theta, M_PI / 2 + (j + 1) * alpha, 1e-9);
    p += d * Eigen::Vector3d(-std::sin((j + 1) * alpha), 0, std::cos((j + 1) * alpha));
  }
  EXPECT_NEAR((data.joint_positions[n] - p).norm(), 0.0, 1e-9);
}

TEST(ChainStatics, TipTendsToTheContinuumArcAtSecondOrder) {
  const double tau = 1.5, EI = 1.5, kappa = tau / EI, phi = kappa * 1.0;
  const Eigen::Vector3d arc(-(1 - std::cos(phi)) / kappa, 0, std::sin(phi) / kappa);
  std::vector<double> err;
  for (int n : {12, 24, 48, 96}) {
    const ChainModel m = compile_chain(static_spec(n), no_gravity(n));
    const ChainData data = settle_under_couple(m, tau, 30.0);
    // the tip vertebra points at the continuum angle of its centre l - d / 2
    EXPECT_NEAR(data.vertebrae[n - 1].theta, M_PI / 2 + kappa * (1.0 - 0.5 / n), 1e-8);
    err.push_back((data.joint_positions[n] - arc).norm());
  }
  for (std::size_t i = 1; i < err.size(); ++i) EXPECT_NEAR(std::log2(err[i - 1] / err[i]), 2.0, 0.05) << "N step " << i;
  // Leading term of the midpoint rule for a chord: |tip| * phi^2 / (24 N^2) (each link is shorter
  // than its arc by the factor sin(a / 2) / (a / 2) = 1 - a^2 / 24, a = phi / N).
  EXPECT_NEAR(err.back(), arc.norm() * std::pow(phi / 96, 2) / 24, 0.02 * err.back());
}

namespace {

// Frequency of mode `mode` (0-based) measured from a small free vibration started in that mode.
struct ModeCheck {
  double predicted, measured;
};

ModeCheck vibrate(int dim, bool gravity, int mode, int links = 24, double radius = 0.03) {
  ChainSpec s;
  s.links = links;
  s.vertebra_radius = radius;
  s.gap = 0.25 / links;
  s.joint_damping = 0.0;
  s.actuator = ChainActuator::kTipCouple;
  s.integrator.max_substep = 5e-4;
  ChainGeometry g;
  g.dimension = dim;
  if (!gravity) g.gravity.setZero();
  const ChainModel m = compile_chain(s, g);
  const chain_ref::Ref r = chain_ref::from(m);
  const int n = m.n_dof;
  const Eigen::VectorXd q0 = Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd M = chain_ref::mass_matrix(r, q0);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) K(i, i) = s.EI / (1.0 / s.links) * (i < m.dofs_per_joint ? 2.0 : 1.0);  // continuum: 2 EI / d at the clamp
  K += chain_ref::gravity_stiffness(r, q0);
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  const int idx = dim == 2 ? mode : 2 * mode;  // 3-D: modes come in theta/q pairs
  const double omega = std::sqrt(es.eigenvalues()(idx));
  const Eigen::VectorXd phi = es.eigenvectors().col(idx);

  ChainData d = make_chain_data(m);
  chain_set_state(m, d, 1e-4 * phi / phi.cwiseAbs().maxCoeff(), Eigen::VectorXd::Zero(n));
  const ChainInput u = make_chain_input(m);
  const double period = 2 * M_PI / omega, dt = std::min(5e-4, period / 200);
  double prev = phi.dot(M * d.q), t_prev = 0.0;
  std::vector<double> crossings;
  while (d.time < 6.25 * period) {
    EXPECT_EQ(chain_step(m, d, dt, u), ChainStatus::kOk);
    const double y = phi.dot(M * d.q);
    if ((prev > 0) != (y > 0)) crossings.push_back(t_prev + dt * prev / (prev - y));
    prev = y, t_prev = d.time;
  }
  const double measured = M_PI * (crossings.size() - 1) / (crossings.back() - crossings.front());
  return {omega, measured};
}

}  // namespace

TEST(ChainVibration, PlanarEigenfrequenciesWithoutGravity) {
  for (int mode = 0; mode < 3; ++mode) {
    const ModeCheck c = vibrate(2, false, mode);
    EXPECT_NEAR(c.measured / c.predicted, 1.0, 0.005) << "mode " << mode + 1 << " omega " << c.predicted;
  }
}

TEST(ChainVibration, PlanarEigenfrequenciesWithGravity) {
  for (int mode = 0; mode < 3; ++mode) {
    const ModeCheck c = vibrate(2, true, mode);
    EXPECT_NEAR(c.measured / c.predicted, 1.0, 0.005) << "mode " << mode + 1 << " omega " << c.predicted;
  }
}

TEST(ChainVibration, SpatialEigenfrequenciesWithGravity) {
  for (int mode = 0; mode < 2; ++mode) {
    const ModeCheck c = vibrate(3, true, mode);
    EXPECT_NEAR(c.measured / c.predicted, 1.0, 0.005) << "mode " << mode + 1 << " omega " << c.predicted;
  }
}

TEST(ChainVibration, FirstModeTendsToTheContinuumCantileverMode) {
  // Without gravity, omega_1 -> 1.8751^2 sqrt(EI / (rho l^4)) (Euler-Bernoulli) at second order in
  // 1 / N with continuum springs. Thin vertebrae (radius 2 mm): the cylinders' rotary inertia, which
  // Euler-Bernoulli neglects, would otherwise leave an N-independent offset of ~1e-3.
  const double continuum = 1.87510407 * 1.87510407 * std::sqrt(1.5 / 0.8);
  const double e24 = std::abs(vibrate(2, false, 0, 24, 0.002).measured / continuum - 1.0);
  const double e48 = std::abs(vibrate(2, false, 0, 48, 0.002).measured / continuum - 1.0);
  std::printf("omega_1 relative error: N = 24 %.3e, N = 48 %.3e\n", e24, e48);
  EXPECT_LT(e24, 0.005);
  EXPECT_NEAR(std::log2(e24 / e48), 2.0, 0.2);
}
