// Gain certificates against spec §7.5 and against independently solved inequalities.
#include "tentacle/control/gain_certificate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tentacle {
namespace {

using V = CertificateVariant;

// Section 5 plant, Theorem 1 gains (spec §7.5 setup).
CertificateChannel paper(double k1 = 20.0, double k2 = 8.0, double M = 10.0, double c = 8.5e-2) {
  CertificateChannel ch;
  ch.I_rho = 1e-3;
  ch.EI = 0.1;
  ch.b = 0.06;
  ch.c = c;
  ch.sigma_c = +1;
  ch.Lambda = 684.0;
  ch.l = 1.0;
  ch.k1 = k1;
  ch.k2 = k2;
  ch.M = M;
  return ch;
}

const InequalityValue& find(const CertificatePoint& p, const std::string& id) {
  for (const auto& q : p.inequalities) {
    if (q.id == id) return q;
  }
  throw std::runtime_error("no inequality " + id);
}

// Smallest positive root of a2 x^2 + a1 x + a0 (independent of the library).
double small_root(double a2, double a1, double a0) {
  const double d = std::sqrt(a1 * a1 - 4.0 * a2 * a0);
  const double r1 = (-a1 + d) / (2.0 * a2), r2 = (-a1 - d) / (2.0 * a2);
  return std::min(r1 > 0 ? r1 : INFINITY, r2 > 0 ? r2 : INFINITY);
}

// Ascending eigenvalues of [[a, b], [b, d]] by the characteristic polynomial.
std::pair<double, double> eig(double a, double b, double d) {
  const double tr = a + d, det = a * d - b * b, s = std::sqrt(tr * tr / 4.0 - det);
  return {tr / 2.0 - s, tr / 2.0 + s};
}

// The variant holds and its best point is (alpha, gamma) within the tolerances (spec digits).
void expect_best(V v, const CertificateChannel& ch, double alpha, double gamma, double tol_alpha, double tol_gamma) {
  const CertificateReport r = certify(v, ch);
  ASSERT_TRUE(r.holds()) << to_string(v) << " M = " << ch.M;
  ASSERT_TRUE(r.scan.at.gamma.has_value());
  EXPECT_NEAR(r.scan.at.alpha, alpha, tol_alpha) << to_string(v) << " M = " << ch.M;
  EXPECT_NEAR(*r.scan.at.gamma, gamma, tol_gamma) << to_string(v) << " M = " << ch.M;
}

TEST(Theorem1Printed, HoldsOnTheSpecIntervalWithEdgesSolvedIndependently) {
  const CertificateChannel ch = paper();
  const CertificateReport r = certify(V::kTheorem1Printed, ch);
  ASSERT_TRUE(r.holds());
  ASSERT_EQ(r.scan.feasible.size(), 1u);
  const double S = 68.4 - 0.085, I = 1e-3, b = 0.06, k1 = 20, k2 = 8, M = 10;
  // Lower edge: (4.4) is quadratic in alpha: alpha (b + k2 - alpha I)(S + k1) - (k1 - M + alpha (b + k2 - M))^2 / 4.
  const double a2 = -I * (S + k1) - 0.25 * (b + k2 - M) * (b + k2 - M);
  const double a1 = (b + k2) * (S + k1) - 0.5 * (k1 - M) * (b + k2 - M);
  const double a0 = -0.25 * (k1 - M) * (k1 - M);
  EXPECT_NEAR(r.scan.feasible[0].lo, small_root(a2, a1, a0), 1e-10);
  // Upper edge: (A2.2) 4 I S = alpha^2.
  EXPECT_NEAR(r.scan.feasible[0].hi, std::sqrt(4.0 * I * S), 1e-10);
  // Spec §7.5: "alpha in (0.0347, 0.5226)". The lower edge agrees (0.03465 rounds to 0.0347). The upper
  // edge is sqrt(4 I_rho S) = 0.52274 exactly (checked above), not the spec's 0.5226 (reported to the lead).
  EXPECT_NEAR(r.scan.feasible[0].lo, 0.0347, 5e-5);
  EXPECT_FALSE(r.scan.feasible[0].lo_at_grid_end);
  // Best gamma ~0.110 at alpha ~0.522, lambda_min(Q) = 7.53, lambda_max(P) = 68.3.
  const CertificatePoint& p = r.scan.at;
  ASSERT_TRUE(p.gamma.has_value());
  EXPECT_NEAR(*p.gamma, 0.110, 5e-4);
  EXPECT_NEAR(p.alpha, 0.522, 1e-3);
  EXPECT_NEAR((*p.Q_eigenvalues)(0), 7.53, 1e-2);
  EXPECT_NEAR(p.P_eigenvalues(1), 68.3, 0.05);
  // P (A2.4) and Q (A2.8) assembled here.
  const double a = p.alpha, q12 = 0.5 * (a * b + k1 + a * k2 - M * (1 + a));
  const auto [qmin, qmax] = eig(b + k2 - a * I, q12, a * (S + k1));
  const auto [pmin, pmax] = eig(I, a * I, S);
  EXPECT_NEAR(*p.gamma, qmin / pmax, 1e-12);
  EXPECT_NEAR((*p.Q_eigenvalues)(1), qmax, 1e-9);
  EXPECT_NEAR(p.P_eigenvalues(0), pmin, 1e-12);
  EXPECT_DOUBLE_EQ((*p.Q)(0, 1), q12);
  EXPECT_DOUBLE_EQ(p.P(0, 1), a * I);
  // Spec §7.1: the P condition S - alpha^2 I_rho > 0 is reported beside (A2.2), not part of the printed set.
  EXPECT_FALSE(find(p, "P>0").defining);
  EXPECT_TRUE(find(p, "P>0").holds());
  // "~0.118 with the correct P condition".
  ASSERT_TRUE(r.with_p_condition.has_value());
  ASSERT_TRUE(r.with_p_condition->at.gamma.has_value());
  EXPECT_NEAR(*r.with_p_condition->at.gamma, 0.118, 5e-4);
  // Its upper edge is the P condition itself, alpha = sqrt(S / I_rho) (the larger root of (4.4) is ~701).
  EXPECT_NEAR(r.with_p_condition->feasible[0].hi, std::sqrt(S / I), 1e-8);
}

TEST(Theorem1Printed, FailsForEveryAlphaAtC850AndHoldsOnlyWithRestoringC) {
  const CertificateReport r = certify(V::kTheorem1Printed, paper(20, 8, 10, 850.0));
  ASSERT_FALSE(r.holds());
  ASSERT_TRUE(r.failure.has_value());
  EXPECT_EQ(r.failure->binding_id, "(A2.2)");
  EXPECT_NE(r.failure->fix.find("S = EI Lambda - sigma_C c = -781.6 <= 0: no alpha satisfies it"), std::string::npos)
      << r.failure->fix;
  EXPECT_EQ(r.failure->never_hold, (std::vector<std::string>{"(4.4)", "(A2.2)"}));
  CertificateChannel restoring = paper(20, 8, 10, 850.0);
  restoring.sigma_c = -1;
  EXPECT_TRUE(certify(V::kTheorem1Printed, restoring).holds());
}

TEST(Theorem1Corrected, FailsAtM10WithPaperGainsAndExplainsTheDampingGain) {
  const CertificateReport r = certify(V::kTheorem1Corrected, paper());
  ASSERT_FALSE(r.holds());
  EXPECT_FALSE(r.with_p_condition.has_value());
  EXPECT_EQ(r.failure->binding_id, "(C2)");
  // (C2) b + k2 - alpha I_rho - M = 8.06 - 10 - 1e-7 at the alpha closest to feasibility (the grid end).
  EXPECT_DOUBLE_EQ(r.failure->alpha, 1e-4);
  EXPECT_NEAR(r.failure->margin, 0.06 + 8 - 1e-7 - 10, 1e-12);
  EXPECT_NE(r.failure->fix.find("needs k2 > M - b + alpha I_rho = 9.94"), std::string::npos) << r.failure->fix;
}

TEST(Theorem1Corrected, HoldsWithK2Of30) {
  expect_best(V::kTheorem1Corrected, paper(20, 30, 10), 0.84, 0.055, 5e-3, 5e-4);
  const CertificateReport r = certify(V::kTheorem1Corrected, paper(20, 30, 10));
  // (C2) edge alpha = (b + k2 - M) / I_rho = 20060 lies off the grid, so the set is bounded by (C3) on both sides.
  for (double edge : {r.scan.feasible[0].lo, r.scan.feasible[0].hi}) {
    EXPECT_NEAR(find(evaluate_certificate(V::kTheorem1Corrected, paper(20, 30, 10), edge), "(C3)").relative_margin(),
                0.0, 1e-9);
  }
}

// Independent of the library's scan: (C1)-(C3) written out here (gain_certificate.hpp), feasibility by a dense
// linear scan of alpha over (0, sqrt(S / I_rho)) (C1's window), the threshold in M by bisection.
bool corrected_t1_feasible_by_brute_force(const CertificateChannel& c) {
  const double S = c.EI * c.Lambda - c.sigma_c * c.c;
  if (!(S > 0)) return false;
  const double amax = std::sqrt(S / c.I_rho);
  const int n = 400000;
  for (int i = 1; i < n; ++i) {
    const double a = amax * i / n;
    const double c2 = c.b + c.k2 - a * c.I_rho - c.M;
    const double q = (c.k1 + a * (c.b + c.k2) + c.M * (1 + a)) / 2;
    if (S - a * a * c.I_rho > 0 && c2 > 0 && c2 * a * (S + c.k1 - c.M) - q * q > 0) return true;
  }
  return false;
}

TEST(Theorem1Corrected, SmallerBoundsAndTheInfeasibilityThresholdOfAnIndependentSolve) {
  expect_best(V::kTheorem1Corrected, paper(20, 8, 1.0), 2.42, 0.071, 5e-3, 5e-4);
  expect_best(V::kTheorem1Corrected, paper(20, 8, 0.0032), 2.61, 0.090, 5e-3, 5e-4);
  // "Infeasible for M >~ 4.5": the threshold from the brute-force scan, then the library on both sides of it
  double lo = 0.0, hi = 10.0;  // feasible at 0, not at 10 (k2 = 8 < M - b)
  ASSERT_TRUE(corrected_t1_feasible_by_brute_force(paper(20, 8, lo)));
  ASSERT_FALSE(corrected_t1_feasible_by_brute_force(paper(20, 8, hi)));
  for (int it = 0; it < 40; ++it) {
    const double mid = 0.5 * (lo + hi);
    (corrected_t1_feasible_by_brute_force(paper(20, 8, mid)) ? lo : hi) = mid;
  }
  RecordProperty("threshold_M", std::to_string(lo));
  EXPECT_NEAR(lo, 4.42, 0.01);  // the figure quoted in the docs
  EXPECT_TRUE(certify(V::kTheorem1Corrected, paper(20, 8, lo * (1 - 1e-3))).holds()) << lo;
  EXPECT_FALSE(certify(V::kTheorem1Corrected, paper(20, 8, lo * (1 + 1e-3))).holds()) << lo;
}

TEST(Theorem2Printed, EquationFourSixFailsAtM10) {
  for (auto [K1, K2, bound] : {std::tuple{25.0, 8.0, 8.03}, std::tuple{15.0, 4.0, 4.03}}) {
    const CertificateReport r = certify(V::kTheorem2Printed, paper(K1, K2, 10.0));
    ASSERT_FALSE(r.holds());
    EXPECT_EQ(r.failure->binding_id, "(4.6)");
    // (4.6) needs M < l b/2 + K2 - l alpha I_rho/2: 8.03 / 4.03 at alpha -> 0.
    char want[64];
    std::snprintf(want, sizeof want, "needs M < l b/2 + K2 - l alpha I_rho/2 = %.4g", bound);
    EXPECT_NE(r.failure->fix.find(want), std::string::npos) << r.failure->fix;
    EXPECT_FALSE(r.scan.at.Q.has_value());  // the paper gives no Q
    EXPECT_FALSE(r.scan.at.gamma.has_value());
    // A bound just below the (4.6) limit passes (4.6) at small alpha.
    EXPECT_TRUE(find(evaluate_certificate(V::kTheorem2Printed, paper(K1, K2, bound - 0.001), 1e-4), "(4.6)").holds());
  }
}

TEST(Theorem2Printed, EquationFourSevenAndTheLargeC) {
  // "(4.7): theta needs M <~ 0.03"; with c = 850, (4.6)-(4.8) hold for M <= 4 (theta and q).
  EXPECT_TRUE(certify(V::kTheorem2Printed, paper(25, 8, 0.03)).holds());
  EXPECT_FALSE(certify(V::kTheorem2Printed, paper(25, 8, 0.04)).holds());
  EXPECT_TRUE(certify(V::kTheorem2Printed, paper(25, 8, 4.0, 850.0)).holds());
  EXPECT_TRUE(certify(V::kTheorem2Printed, paper(15, 4, 4.0, 850.0)).holds());
  // (A3.7) P > 0 is 4C > alpha^2 l I_rho, (4.8) is 4C > alpha^2 I_rho: same at l = 1, not at l = 0.5.
  CertificateChannel half = paper(25, 8, 0.0);
  half.l = 0.5;
  const CertificateReport r = certify(V::kTheorem2Printed, half);
  EXPECT_NEAR(r.scan.feasible.back().hi, 2.0 * std::sqrt(0.085 / 1e-3), 1e-9);
  EXPECT_NEAR(r.with_p_condition->feasible.back().hi, 2.0 * std::sqrt(0.085 / (0.5 * 1e-3)), 1e-9);
}

TEST(Theorem2Corrected, ThetaAndQChannels) {
  expect_best(V::kTheorem2Corrected, paper(25, 8, 0.0), 0.58, 0.29, 5e-3, 5e-3);
  expect_best(V::kTheorem2Corrected, paper(15, 4, 0.0), 0.50, 0.25, 5e-3, 5e-3);
  // "theta feasible for M <~ 4, q for M <~ 2, M = 10 infeasible". Measured limits are 4.89 and 2.62
  // (spec's "<~" values are conservative).
  EXPECT_TRUE(certify(V::kTheorem2Corrected, paper(25, 8, 4.0)).holds());
  EXPECT_TRUE(certify(V::kTheorem2Corrected, paper(15, 4, 2.0)).holds());
  EXPECT_FALSE(certify(V::kTheorem2Corrected, paper(25, 8, 10.0)).holds());
  EXPECT_FALSE(certify(V::kTheorem2Corrected, paper(15, 4, 10.0)).holds());
  EXPECT_FALSE(certify(V::kTheorem2Corrected, paper(25, 8, 5.0)).holds());
  EXPECT_FALSE(certify(V::kTheorem2Corrected, paper(15, 4, 2.7)).holds());
  // c = 850: k_c = K1 - l^2 c / 2 < 0.
  const CertificateReport big = certify(V::kTheorem2Corrected, paper(25, 8, 0.0, 850.0));
  ASSERT_FALSE(big.holds());
  EXPECT_EQ(big.failure->binding_id, "(B1)");
  EXPECT_NE(big.failure->fix.find("needs K1 > sigma_C l^2 c/2 + alpha^2 m = 425"), std::string::npos) << big.failure->fix;
}

TEST(Theorem2Corrected, MatricesMatchTheClosedLoopOfSection6) {
  const CertificateChannel ch = paper(25, 8, 2.0);
  const double a = 0.7, m = 0.5e-3, d = 0.03 + 8, k = 25 - 0.0425, M = 2.0;
  const CertificatePoint p = evaluate_certificate(V::kTheorem2Corrected, ch, a);
  EXPECT_DOUBLE_EQ(p.P(0, 0), m);
  EXPECT_DOUBLE_EQ(p.P(0, 1), a * m);
  EXPECT_NEAR(p.P(1, 1), k, 1e-14);
  EXPECT_NEAR((*p.Q)(0, 0), d - a * m - M, 1e-12);
  EXPECT_NEAR((*p.Q)(0, 1), -0.5 * (a * d + M * (1 + a)), 1e-12);
  EXPECT_NEAR((*p.Q)(1, 1), a * (k - M), 1e-12);
}

// Poles of theorem's reduced model for ch against the quadratic formula on (m, d, k) and the spec values.
ReducedPoles expect_poles(int theorem, const CertificateChannel& ch, long double m, long double d, long double k,
                          double spec_slow, double tol_slow, double spec_fast, double tol_fast) {
  const long double s = std::sqrt(d * d - 4 * m * k);
  const auto slow = static_cast<double>((-d + s) / (2 * m)), fast = static_cast<double>((-d - s) / (2 * m));
  const ReducedPoles p = reduced_poles(theorem, ch);
  EXPECT_NEAR(p.slow.real(), slow, 1e-9 * std::abs(slow));
  EXPECT_NEAR(p.fast.real(), fast, 1e-9 * std::abs(fast));
  EXPECT_NEAR(p.slow.real(), spec_slow, tol_slow);
  EXPECT_NEAR(p.fast.real(), spec_fast, tol_fast);
  return p;
}

TEST(ReducedPoles, MatchTheQuadraticFormulaAndTheSpec) {
  // Spec §7.5: A -10.97, -8049; B theta -3.11, -1.6e4; q -3.71, -8.1e3.
  const ReducedPoles a = expect_poles(1, paper(), 1e-3L, 8.06L, 68.315L + 20.0L, -10.97, 5e-3, -8049, 0.5);
  const ReducedPoles th = expect_poles(2, paper(25, 8), 0.5e-3L, 8.03L, 25.0L - 0.0425L, -3.11, 5e-3, -1.6e4, 0.05e4);
  const ReducedPoles q = expect_poles(2, paper(15, 4), 0.5e-3L, 4.03L, 15.0L - 0.0425L, -3.71, 5e-3, -8.1e3, 0.05e3);
  EXPECT_TRUE(a.stable() && th.stable() && q.stable());
  // Underdamped case: complex pair with real part -d / 2m.
  const ReducedPoles u = reduced_poles(1, paper(20, 0.0, 0.0));
  EXPECT_NEAR(u.slow.real(), -0.06 / 2e-3, 1e-9);
  EXPECT_NEAR(std::abs(u.slow.imag()), std::sqrt(4e-3 * 88.315 - 0.06 * 0.06) / 2e-3, 1e-6);
}

TEST(GainCertificateInput, InvalidChannelListsEveryProblem) {
  CertificateChannel ch = paper();
  ch.I_rho = -1;
  ch.sigma_c = 0;
  ch.M = NAN;
  const Diagnostics d = validate_certificate_channel(ch, "plant.theta");
  EXPECT_EQ(d.to_string(),
            "plant.theta.I_rho = -1: must be > 0\nplant.theta.sigma_c = 0: must be +1 or -1\n"
            "plant.theta.M = nan: must be finite\n");
  try {
    certify(V::kTheorem1Corrected, ch);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.diagnostics().items().size(), 3u);
    EXPECT_EQ(e.diagnostics().items()[0].to_string(), "I_rho = -1: must be > 0");
  }
}

TEST(GainCertificateInput, CallerMisuseThrowsWithExpectedAndGot) {
  try {
    evaluate_certificate(V::kTheorem1Corrected, paper(), 0.0);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "evaluate_certificate: expected alpha > 0 and finite, got 0");
  }
  try {
    reduced_poles(3, paper());
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "reduced_poles: expected theorem 1 or 2, got 3");
  }
  AlphaGrid bad;
  bad.alpha_min = 1.0;
  bad.alpha_max = 0.5;
  EXPECT_THROW(certify(V::kTheorem1Corrected, paper(), bad), std::invalid_argument);
}

}  // namespace
}  // namespace tentacle
