// check-gains text and JSON reports and the exit status rule.
#include "tentacle/io/certificate_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

namespace tentacle {
namespace {

ScenarioSpec sequence1(double k2) {
  ScenarioSpec s;
  s.name = "seq1";
  PhaseSpec p;
  p.name = "sequence1";
  p.controller.kind = ControllerKind::kTheorem1;
  p.controller.k1 = {20, 20};
  p.controller.k2 = {k2, k2};
  p.controller.M = 10;
  s.phases = {p};
  return s;
}

TEST(CertificateReport, ExitStatusFollowsTheCorrectedConditionsOnly) {
  // Printed Theorem 1 holds at k2 = 8 but the corrected one fails: exit 1. k2 = 30: both hold, exit 0.
  const CheckGainsResult bad = check_gains(sequence1(8));
  EXPECT_TRUE(bad.checks.at(0).printed.holds());
  EXPECT_EQ(check_gains_exit_status(bad), 1);
  EXPECT_EQ(check_gains_exit_status(check_gains(sequence1(30))), 0);
  // Nothing checked: vacuously 0.
  ScenarioSpec none;
  none.phases = {PhaseSpec{}};
  EXPECT_EQ(check_gains_exit_status(check_gains(none)), 0);
}

// The numbers the text report prints, solved here from the formulas of gain_certificate.hpp (Theorem 1, w =
// 0.12012 m, I_rho = 1e-3, EI = 0.1, b = 0.06, c = 0.085, k1 = 20, k2 = 8, M = 10), not copied from a run.
TEST(CertificateReport, PrintedNumbersMatchAnIndependentSolve) {
  const double I = 1e-3, EI = 0.1, b = 0.06, c = 0.085, k1 = 20, k2 = 8, M = 10, w = 0.12012;
  const double Lambda = std::numbers::pi * std::numbers::pi / (w * w), S = EI * Lambda - c;
  // reduced model I s^2 + (b + k2) s + (S + k1) = 0
  const double disc = std::sqrt((b + k2) * (b + k2) - 4 * I * (S + k1));
  const double slow = (-(b + k2) + disc) / (2 * I), fast = (-(b + k2) - disc) / (2 * I);
  // (A2.2) 4 I S - alpha^2 > 0: the printed window's upper edge sqrt(4 I S)
  const double a_hi = std::sqrt(4 * I * S);
  // (C2) at the grid's first alpha = 1e-4: margin b + k2 - alpha I - M, fix k2 > M - b + alpha I
  const double a0 = 1e-4, margin = b + k2 - a0 * I - M, need = M - b + a0 * I;
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.4g, %.4g 1/s", slow, fast);
  const std::string poles = buf;
  std::snprintf(buf, sizeof buf, "%.4g)", a_hi);
  const std::string window = buf;
  std::snprintf(buf, sizeof buf, "binding (C2) at alpha = 0.0001: margin %.3g", margin);
  const std::string binding = buf;
  std::snprintf(buf, sizeof buf, "needs k2 > M - b + alpha I_rho = %.3g", need);
  const std::string fix = buf;
  const std::string t = certificate_to_text(check_gains(sequence1(8), 0.1));
  for (const std::string& want : {poles, window, binding, fix})
    EXPECT_NE(t.find(want), std::string::npos) << "missing: " << want << "\n" << t;
}

// Formatting test: the layout of the text report (its strings were taken from the report itself; the numbers in
// them are checked independently by PrintedNumbersMatchAnIndependentSolve).
TEST(CertificateReport, TextNamesTheVerdictTheBindingInequalityAndTheFix) {
  const std::string t = certificate_to_text(check_gains(sequence1(8), 0.1));
  for (const char* want : {"phase 0 \"sequence1\"   Theorem 1   channel theta",
                           "k1 = 20 N/rad   k2 = 8 N s/rad   M = 10",
                           "printed   ((4.3), (4.4), (A2.2))   HOLDS",
                           "alpha in (0.03465, 0.5228)",  // w = 0.12012 m: Lambda = 684.02, sqrt(4 I_rho S) = 0.52275
                           "corrected ((C1)-(C3))   FAILS",
                           "binding (C2) at alpha = 0.0001: margin -1.94",
                           "(necessary, not sufficient: re-check the others): needs k2 > M - b + alpha I_rho = 9.94",
                           "-10.97, -8049 1/s   (stable)",
                           "synthesis (gamma >= 0.1 1/s, minimum k1 + k2):",
                           "with P > 0 instead of (A2.2):   holds",
                           "verdict: corrected conditions FAIL for 1 of 1 checked channel(s) -> exit status 1"}) {
    EXPECT_NE(t.find(want), std::string::npos) << "missing: " << want << "\n" << t;
  }
  // Rows are aligned: every inequality row starts its formula at the same column.
  std::size_t col = std::string::npos;
  for (std::size_t pos = t.find("        ("); pos != std::string::npos; pos = t.find("\n        (", pos + 1)) {
    const std::size_t start = t[pos] == '\n' ? pos + 1 : pos;
    const std::size_t end = t.find('\n', start);
    const std::string row = t.substr(start, end - start);
    // Formula start: after "rel", its number and the spaces around it.
    std::size_t f = row.find("rel ") + 3;
    f = row.find_first_not_of(' ', f);
    f = row.find_first_of(' ', f);
    f = row.find_first_not_of(' ', f);
    if (col == std::string::npos) col = f;
    EXPECT_EQ(f, col) << row;
  }
}

// Formatting test: the JSON keys and the values of the report (the numbers are those of the text report).
TEST(CertificateReport, JsonCarriesEveryNumberOfTheReport) {
  const CheckGainsResult r = check_gains(sequence1(8), 0.1);
  const nlohmann::json j = nlohmann::json::parse(certificate_to_json(r));
  EXPECT_EQ(j["scenario"], "seq1");
  EXPECT_EQ(j["exit_status"], 1);
  EXPECT_EQ(j["corrected_hold"], false);
  EXPECT_EQ(j["synthesis_gamma"], 0.1);
  EXPECT_EQ(j["alpha_grid"]["points_per_decade"], 100);
  const auto& c = j["checks"].at(0);
  EXPECT_EQ(c["channel"], "theta");
  EXPECT_EQ(c["theorem"], 1);
  EXPECT_EQ(c["printed"]["variant"], "theorem1_printed");
  EXPECT_EQ(c["printed"]["holds"], true);
  EXPECT_DOUBLE_EQ(c["printed"]["feasible_alpha"][0]["lo"].get<double>(), r.checks[0].printed.scan.feasible[0].lo);
  EXPECT_DOUBLE_EQ(c["printed"]["gamma_star"].get<double>(), *r.checks[0].printed.scan.at.gamma);
  EXPECT_EQ(c["printed"]["inequalities"].size(), 4u);
  EXPECT_FALSE(c["printed"]["with_p_condition"].is_null());
  EXPECT_EQ(c["corrected"]["holds"], false);
  EXPECT_TRUE(c["corrected"]["gamma_star"].is_null());
  EXPECT_EQ(c["corrected"]["failure"]["binding"], "(C2)");
  EXPECT_TRUE(c["corrected"]["with_p_condition"].is_null());
  EXPECT_DOUBLE_EQ(c["poles"]["slow"][0].get<double>(), r.checks[0].poles.slow.real());
  EXPECT_EQ(c["synthesis"]["found"], true);
  EXPECT_DOUBLE_EQ(c["synthesis"]["k2"].get<double>(), r.checks[0].synthesis->k2);
  EXPECT_EQ(c["suggestion"]["found"], true);
  EXPECT_DOUBLE_EQ(c["inputs"]["Lambda"].get<double>(), r.checks[0].target.inputs.Lambda);
}

}  // namespace
}  // namespace tentacle
