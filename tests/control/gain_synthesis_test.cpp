// Gain synthesis: certified, minimal along k1 + k2, and "none exists" with the derived gamma bound.
#include "tentacle/control/gain_synthesis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace tentacle {
namespace {

using V = CertificateVariant;

CertificateChannel plant(double M, double c = 8.5e-2) {
  CertificateChannel ch;  // Section 5 plant, Lambda = 684, l = 1
  ch.M = M;
  ch.c = c;
  return ch;
}

double best_gamma(V v, CertificateChannel ch, double k1, double k2) {
  ch.k1 = k1;
  ch.k2 = k2;
  const CertificateReport r = certify(v, ch);
  return r.holds() && r.scan.at.gamma ? *r.scan.at.gamma : 0.0;
}

void expect_minimal_certified(V v, const CertificateChannel& ch, double gamma) {
  const GainSynthesis s = synthesize_gains(v, ch, gamma);
  ASSERT_TRUE(s.found) << s.reason;
  // Certified at the reported alpha, and by the independent alpha scan.
  CertificateChannel c = ch;
  c.k1 = s.k1;
  c.k2 = s.k2;
  const CertificatePoint p = evaluate_certificate(v, c, s.alpha);
  EXPECT_TRUE(p.feasible());
  ASSERT_TRUE(p.gamma.has_value());
  EXPECT_GE(*p.gamma, gamma);
  EXPECT_GE(best_gamma(v, ch, s.k1, s.k2), gamma);
  // 1 % smaller gains are not enough, and nothing on the line k1 + k2 = 0.99 (k1* + k2*) is.
  EXPECT_LT(best_gamma(v, ch, 0.99 * s.k1, 0.99 * s.k2), gamma);
  const double T = 0.99 * (s.k1 + s.k2);
  for (int i = 0; i <= 20; ++i) {
    const double k1 = T * i / 20.0;
    EXPECT_LT(best_gamma(v, ch, k1, T - k1), gamma) << "k1 = " << k1 << ", k2 = " << T - k1;
  }
}

TEST(GainSynthesis, Theorem1GainsAreCertifiedAndMinimal) {
  expect_minimal_certified(V::kTheorem1Corrected, plant(10.0), 0.1);
  expect_minimal_certified(V::kTheorem1Corrected, plant(1.0), 0.3);
}

TEST(GainSynthesis, Theorem2GainsAreCertifiedAndMinimal) {
  CertificateChannel ch = plant(10.0);
  expect_minimal_certified(V::kTheorem2Corrected, ch, 0.3);
  ch.l = 0.5;
  expect_minimal_certified(V::kTheorem2Corrected, ch, 0.2);
}

TEST(GainSynthesis, Theorem1SupremumIsAnUpperBoundAndApproachedByLargeGains) {
  const CertificateChannel ch = plant(10.0);
  // Independent: max over a fine alpha grid of alpha (S - alpha^2 I - 2M(1 + alpha)) / ((1 + alpha^2) lambda_max(P)).
  const double S = 68.315, I = 1e-3, M = 10.0;
  double sup = 0.0, at = 0.0;
  for (int i = 0; i <= 400000; ++i) {
    const double a = 0.3 + 0.7 * i / 400000.0;
    const double tr = I + S, det = I * S - a * a * I * I, pmax = tr / 2 + std::sqrt(tr * tr / 4 - det);
    const double g = a * (S - a * a * I - 2 * M * (1 + a)) / ((1 + a * a) * pmax);
    if (g > sup) sup = g, at = a;
  }
  const auto [g_sup, a_sup] = gamma_supremum(V::kTheorem1Corrected, ch);
  EXPECT_NEAR(g_sup, sup, 1e-9);
  EXPECT_NEAR(a_sup, at, 1e-5);
  EXPECT_NEAR(g_sup, 0.2363, 5e-5);
  // Never exceeded by any gains we try, approached along k1 = alpha k2 -> infinity.
  for (double k1 : {0.0, 5.0, 50.0, 500.0, 5e4}) {
    for (double k2 : {12.0, 40.0, 400.0, 4e4}) EXPECT_LE(best_gamma(V::kTheorem1Corrected, ch, k1, k2), g_sup);
  }
  EXPECT_GT(best_gamma(V::kTheorem1Corrected, ch, a_sup * 1e6, 1e6), g_sup - 1e-3);
  // So a larger gamma has no gains, and the reason says why.
  const GainSynthesis s = synthesize_gains(V::kTheorem1Corrected, ch, 0.3);
  EXPECT_FALSE(s.found);
  EXPECT_NE(s.reason.find("gamma = 0.3 1/s is at or above gamma_sup = 0.2363 1/s"), std::string::npos) << s.reason;
}

TEST(GainSynthesis, Theorem2SupremumIsOneHalf) {
  const CertificateChannel ch = plant(10.0);
  const double big = best_gamma(V::kTheorem2Corrected, ch, 1e6, 1e6);
  EXPECT_GT(big, 0.499);
  EXPECT_LT(big, 0.5);
  const GainSynthesis s = synthesize_gains(V::kTheorem2Corrected, ch, 0.5);
  EXPECT_FALSE(s.found);
  EXPECT_NE(s.reason.find("gamma < alpha / (1 + alpha^2) <= 1/2"), std::string::npos) << s.reason;
}

TEST(GainSynthesis, NoGainsForANegativeStiffnessOrAHugeBound) {
  const GainSynthesis neg = synthesize_gains(V::kTheorem1Corrected, plant(10.0, 850.0), 0.01);
  EXPECT_FALSE(neg.found);
  EXPECT_NE(neg.reason.find("S = EI Lambda - sigma_C c = -781.6 <= 0"), std::string::npos) << neg.reason;
  const GainSynthesis huge = synthesize_gains(V::kTheorem1Corrected, plant(40.0), 0.01);
  EXPECT_FALSE(huge.found);
  EXPECT_NE(huge.reason.find("M < S / 2 = 34.16"), std::string::npos) << huge.reason;
  // Just below S / 2 some gains exist (the bound is sharp in M).
  EXPECT_TRUE(synthesize_gains(V::kTheorem1Corrected, plant(33.0), 1e-4).found);
}

TEST(GainSynthesis, CallerMisuse) {
  try {
    synthesize_gains(V::kTheorem1Printed, plant(1.0), 0.1);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "synthesize_gains: expected theorem1_corrected or theorem2_corrected, got theorem1_printed");
  }
  try {
    synthesize_gains(V::kTheorem2Corrected, plant(1.0), -1.0);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "synthesize_gains: expected gamma > 0 and finite, got -1");
  }
}

}  // namespace
}  // namespace tentacle
