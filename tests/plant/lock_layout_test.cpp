// Every lock layout (none, proximal, distal, all) with a continuous linear law tau = tau0 + a . w + b . v and
// open loop: the IMEX schemes (ARS(2,2,2), SBDF2) against explicit RK4 converged in dt (dt = 1e-6), and the
// recorded torque d.tau equal to the law evaluated at the end-of-step state (the applied torque).
// The law's rows a, b cover the whole arm, including a rigid locked suffix (spec §3.3: the suffix follows its
// last free node, so its feedback acts there). Before the fold the implicit stages dropped b . v of the
// suffix and the recorded torque was not the applied one (issue 7, §1): this test fails on that code.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {
namespace {

constexpr double kRest = std::numbers::pi / 2;

struct Case {
  const char* name;
  std::vector<int> locked;
  bool law;
  int dimension;
};

PlantSpec arm(int dimension) {
  PlantSpec p;
  p.nodes = 48;
  p.dimension = dimension;
  p.initial.kind = InitialShapeSpec::Kind::kConstantCurvature;
  p.initial.kappa = {0.8, -0.3};  // a bent start, so every layout moves
  return p;
}

// a feedback law in the style of (4.2): weights over the whole arm, heavier towards the tip, with rate feedback
void make_law(const DistributedModel& m, Eigen::VectorXd& a, Eigen::VectorXd& b) {
  a.resize(m.n_nodes);
  b.resize(m.n_nodes);
  for (int i = 0; i < m.n_nodes; ++i) {
    const double s = m.s(i);
    a(i) = -0.02 * m.ds * (1.0 + 2.0 * s);
    b(i) = -0.004 * m.ds * (1.0 + 3.0 * s * s);
  }
}

struct RunResult {
  std::array<Eigen::VectorXd, 2> w;
  double max_tau_mismatch = 0.0;  // max over steps of |d.tau - law(w, v)| / (1 + |law|)
};

RunResult simulate(const Case& c, IntegratorScheme scheme, double dt, double T) {
  const PlantSpec p = arm(c.dimension);
  IntegratorSpec integ;
  integ.scheme = scheme;
  integ.dt = dt;
  const DistributedModel m = compile_distributed(p, integ, {{}, c.locked});
  DistributedData d = make_distributed_data(m);
  // half a time unit free at rest torque 0 would be static; start the lock at the bent initial shape
  set_layout(m, d, 1);
  Eigen::VectorXd a, b;
  make_law(m, a, b);
  BoundaryTorque u;
  u.offset = {0.03, -0.01};
  if (c.law) {
    u.a = {&a, c.dimension == 3 ? &a : nullptr};
    u.b = {&b, c.dimension == 3 ? &b : nullptr};
    set_feedback(m, d, u.a, u.b);
  }
  RunResult r;
  const long steps = std::lround(T / dt);
  for (long k = 0; k < steps; ++k) {
    EXPECT_EQ(step_distributed(m, d, u), PlantStatus::kOk) << c.name << " step " << k;
    for (int ch = 0; ch < m.n_channels; ++ch) {
      double law = u.offset[ch];
      if (u.a[ch] != nullptr) law += u.a[ch]->dot(d.w[ch]) + u.b[ch]->dot(d.v[ch]);
      r.max_tau_mismatch = std::max(r.max_tau_mismatch, std::abs(d.tau[ch] - law) / (1.0 + std::abs(law)));
    }
  }
  r.w = d.w;
  return r;
}

double max_diff(const RunResult& x, const RunResult& y, int nc) {
  double e = 0.0;
  for (int ch = 0; ch < nc; ++ch) e = std::max(e, (x.w[ch] - y.w[ch]).cwiseAbs().maxCoeff());
  return e;
}

class LockLayouts : public ::testing::TestWithParam<Case> {};

TEST_P(LockLayouts, ImexAgreesWithConvergedRk4AtSecondOrderAndRecordsTheAppliedTorque) {
  const Case& c = GetParam();
  const int nc = c.dimension == 3 ? 2 : 1;
  const double T = 0.05;
  const RunResult ref = simulate(c, IntegratorScheme::kRk4, 1e-6, T);
  EXPECT_LT(ref.max_tau_mismatch, 1e-12) << "rk4";
  for (IntegratorScheme s : {IntegratorScheme::kArs222, IntegratorScheme::kSbdf2}) {
    const char* sn = s == IntegratorScheme::kArs222 ? "ars222" : "sbdf2";
    const double dts[3] = {2e-4, 1e-4, 5e-5};
    double e[3];
    for (int k = 0; k < 3; ++k) {
      const RunResult r = simulate(c, s, dts[k], T);
      e[k] = max_diff(r, ref, nc);
      EXPECT_LT(r.max_tau_mismatch, 1e-12) << sn << " dt " << dts[k];
    }
    const std::string data = std::string(sn) + " errors vs rk4 at dt = 2e-4, 1e-4, 5e-5: " + std::to_string(e[0]) +
                             " " + std::to_string(e[1]) + " " + std::to_string(e[2]) + " rad";
    // the agreement itself (a wrong law gives an O(1) difference)
    EXPECT_LT(e[2], 1e-4) << data;
    if (c.locked.size() == 2) {
      EXPECT_EQ(e[2], 0.0) << data;  // nothing moves
      continue;
    }
    // and the observed order of the IMEX error against the converged reference: 2 +- 0.3
    EXPECT_NEAR(std::log2(e[0] / e[1]), 2.0, 0.3) << data;
    EXPECT_NEAR(std::log2(e[1] / e[2]), 2.0, 0.3) << data;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, LockLayouts,
    ::testing::Values(Case{"none_law", {}, true, 2}, Case{"proximal_law", {1}, true, 2},
                      Case{"distal_law", {2}, true, 2}, Case{"all_law", {1, 2}, true, 2},
                      Case{"none_open", {}, false, 2}, Case{"proximal_open", {1}, false, 2},
                      Case{"distal_open", {2}, false, 2}, Case{"all_open", {1, 2}, false, 2},
                      Case{"distal_law_3d", {2}, true, 3}, Case{"proximal_law_3d", {1}, true, 3}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// The rigid suffix follows its last free node: w_i - w_L is the lock-time offset, v_i = v_L.
TEST(LockLayouts, DistalSuffixStaysRigid) {
  const PlantSpec p = arm(2);
  IntegratorSpec integ;
  const DistributedModel m = compile_distributed(p, integ, {{2}});
  DistributedData d = make_distributed_data(m);
  const Eigen::VectorXd w0 = d.w[0];
  Eigen::VectorXd a, b;
  make_law(m, a, b);
  BoundaryTorque u;
  u.offset = {0.03, 0.0};
  u.a = {&a, nullptr};
  u.b = {&b, nullptr};
  set_feedback(m, d, u.a, u.b);
  for (int k = 0; k < 200; ++k) ASSERT_EQ(step_distributed(m, d, u), PlantStatus::kOk);
  const int L = m.layouts[0].last_free;
  EXPECT_EQ(L, 24);
  EXPECT_GT(std::abs(d.w[0](L) - w0(L)), 1e-3);  // it moved
  for (int i = L + 1; i < m.n_nodes; ++i) {
    EXPECT_NEAR(d.w[0](i) - d.w[0](L), w0(i) - w0(L), 1e-14);
    EXPECT_EQ(d.v[0](i), d.v[0](L));
  }
}

// compile_distributed validates its inputs (distributed_plant.hpp): every problem as field = value: rule.
std::string compile_error(const PlantSpec& p, const IntegratorSpec& integ, const std::vector<std::vector<int>>& locks) {
  try {
    (void)compile_distributed(p, integ, locks);
  } catch (const InputError& e) {
    return e.diagnostics().to_string();
  }
  return "";
}

TEST(CompileDistributed, RejectsNegativeStiffnessAndBadLocks) {
  PlantSpec p;
  p.theta.EI = -0.1;
  IntegratorSpec integ;
  const std::string msg = compile_error(p, integ, {{3}, {1, 1}});
  EXPECT_NE(msg.find("plant.theta.EI = -0.1: must be > 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lock_patterns[0][0] = 3: must be a segment index in 1..2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lock_patterns[1] = [1, 1]: must not repeat a segment"), std::string::npos) << msg;
}

TEST(CompileDistributed, AnOffGridSegmentEndIsAnInputErrorNamingTheNearestNodesAndAFittingGrid) {
  PlantSpec p;
  p.segments = {0.3, 1.0};
  p.nodes = 96;  // 0.3 * 96 = 28.8: between s = 28/96 = 0.29167 and 29/96 = 0.30208
  IntegratorSpec integ;
  const std::string msg = compile_error(p, integ, {{1}});
  EXPECT_NE(msg.find("plant.segments[0] = 0.3: must lie on a grid node of plant.nodes = 96 (nearest: s = "
                     "0.2916666666666667 and s = 0.3020833333333333); plant.nodes = 100 puts every segment end on a node"),
            std::string::npos)
      << msg;
  p.nodes = 100;
  EXPECT_EQ(compile_error(p, integ, {{1}}), "");
}

TEST(CompileDistributed, ASingularStageMatrixIsAnInputErrorOnTheTimeStep) {
  // N = 2 with segment 1 locked leaves one free node (the tip): A = -2 e + c / I_rho with e = 2 EI / (I_rho ds^2)
  // on the ghost-node row. I_rho = EI = 1, c = 9, ds = 1/2: A = -16 + 9... no: e = EI / (I_rho ds^2) = 4 and the
  // tip row's diagonal is -2 e + c / I_rho = 1, so the ARS222 stage 1 - g^2 A vanishes at g = gamma dt = 1.
  PlantSpec p;
  p.nodes = 2;
  p.theta = {1.0, 1.0, 0.0, 9.0};
  IntegratorSpec integ;
  integ.scheme = IntegratorScheme::kArs222;
  const double gamma = 1.0 - 1.0 / std::sqrt(2.0);
  for (double rel : {0.0, 1e-14, -1e-14}) {  // exactly singular and singular to working precision
    integ.dt = (1.0 + rel) / gamma;
    const std::string msg = compile_error(p, integ, {{1}});
    EXPECT_NE(msg.find("integrator.dt = "), std::string::npos) << msg;
    EXPECT_NE(msg.find("the implicit ARS222 stage matrix"), std::string::npos) << msg;
    EXPECT_NE(msg.find("of plant.theta with locked = [1] is singular"), std::string::npos) << msg;
    EXPECT_NE(msg.find("reduce integrator.dt"), std::string::npos) << msg;
  }
  integ.dt = 0.5 / gamma;  // g = 1/2: 1 - 1/4, regular
  EXPECT_EQ(compile_error(p, integ, {{1}}), "");
}

// A law whose rate gain on the tip makes 1 - c . u of the Sherman-Morrison correction vanish: the step reports
// kSingularFeedback ("singular_feedback"), for the exact zero and within the relative tolerance, never "non-finite".
TEST(SingularFeedback, AVanishingShermanMorrisonDenominatorIsItsOwnStatus) {
  PlantSpec p;
  p.nodes = 16;
  IntegratorSpec integ;
  integ.scheme = IntegratorScheme::kArs222;
  const DistributedModel m = compile_distributed(p, integ, {{}});
  const int n = m.layouts[0].n_free();
  const double u_last = m.ops[0][0].ars.u(n - 1);  // the tip torque's column at the tip node
  for (double rel : {0.0, 1e-13, -1e-13}) {
    DistributedData d = make_distributed_data(m);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(m.n_nodes), b = Eigen::VectorXd::Zero(m.n_nodes);
    b(m.n_nodes - 1) = (1.0 + rel) / u_last;  // c . u = b_N u_N = 1 (1 + rel)
    BoundaryTorque u;
    u.a = {&a, nullptr};
    u.b = {&b, nullptr};
    set_feedback(m, d, u.a, u.b);
    const PlantStatus st = step_distributed(m, d, u);
    EXPECT_EQ(st, PlantStatus::kSingularFeedback) << rel;
    EXPECT_STREQ(to_string(st), "singular_feedback");
  }
  // a regular gain steps
  DistributedData d = make_distributed_data(m);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(m.n_nodes), b = Eigen::VectorXd::Zero(m.n_nodes);
  b(m.n_nodes - 1) = 0.5 / u_last;
  BoundaryTorque u;
  u.a = {&a, nullptr};
  u.b = {&b, nullptr};
  set_feedback(m, d, u.a, u.b);
  EXPECT_EQ(step_distributed(m, d, u), PlantStatus::kOk);
}

}  // namespace
}  // namespace tentacle
