// Human explanation of a certificate that fails at every alpha: the binding inequality at the alpha
// closest to feasibility, by how much, and what would fix it (solved for a gain or for M).
#include <cmath>
#include <cstdio>
#include <string>

#include "certificate_internal.hpp"

namespace tentacle::internal {

namespace {

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// The interval of k1 where -k1^2/4 + b1 k1 + b0 > 0 (a concave quadratic), as text.
std::string k1_window(double b1, double b0, const std::string& what) {
  const double disc = b1 * b1 + b0;  // roots 2 b1 -+ 2 sqrt(b1^2 + b0)
  if (disc <= 0.0) return "no k1 satisfies " + what + " at this alpha and k2: raise k2";
  const double r1 = 2.0 * (b1 - std::sqrt(disc)), r2 = 2.0 * (b1 + std::sqrt(disc));
  if (r2 <= 0.0) return "no k1 >= 0 satisfies " + what + " at this alpha and k2: raise k2";
  if (r1 <= 0.0) return what + " holds at this alpha for k1 < " + num(r2);
  return what + " holds at this alpha for k1 in (" + num(r1) + ", " + num(r2) + ")";
}

std::string stiffness_sign(double S, const CertificateChannel& ch) {
  return "S = EI Lambda - sigma_C c = " + num(S) + " <= 0: no alpha satisfies it; it needs sigma_C c < EI Lambda = " +
         num(ch.EI * ch.Lambda);
}

std::string fix_for(const std::string& id, CertificateVariant v, const CertificateChannel& ch, double a) {
  const double S = theorem1_stiffness(ch), I = ch.I_rho, M = ch.M, l = ch.l;
  if (theorem_of(v) == 1) {
    if (id == "(4.3)") return "needs k2 > alpha I_rho - b = " + num(a * I - ch.b);
    if (id == "(C2)") {
      return "needs k2 > M - b + alpha I_rho = " + num(M - ch.b + a * I) + " (at least M - b = " + num(M - ch.b) +
             " for any alpha), or M < b + k2 - alpha I_rho = " + num(ch.b + ch.k2 - a * I);
    }
    if (id == "(A2.2)") return S <= 0.0 ? stiffness_sign(S, ch) : "needs alpha < 2 sqrt(I_rho S) = " + num(2.0 * std::sqrt(I * S));
    if (id == "(C1)" || id == "P>0") return S <= 0.0 ? stiffness_sign(S, ch) : "needs alpha < sqrt(S / I_rho) = " + num(std::sqrt(S / I));
    if (id == "(4.4)") {
      const double A = a * (ch.b + ch.k2 - a * I), r = a * (ch.b + ch.k2) - M * (1.0 + a);
      if (A <= 0.0) return "needs (4.3) first";
      return k1_window(A - 0.5 * r, A * S - 0.25 * r * r, "(4.4)");
    }
    if (id == "(C3)") {
      if (S - 2.0 * M <= 0.0) {
        return "no gains can satisfy (C1)-(C3) at this M: they need S - alpha^2 I_rho - 2 M (1 + alpha) > 0 for some "
               "alpha, i.e. M < S / 2 = " + num(0.5 * S);
      }
      const double A = a * (ch.b + ch.k2 - a * I - M), r = a * (ch.b + ch.k2) + M * (1.0 + a);
      if (A <= 0.0) return "needs (C2) first";
      return k1_window(A - 0.5 * r, A * (S - M) - 0.25 * r * r, "(C3)");
    }
  } else {
    const double C = ch.sigma_c * ch.c, l2 = l * l, m = 0.5 * l2 * I, d = 0.5 * l2 * ch.b + ch.k2;
    if (id == "(4.6)") {
      const double bound = 0.5 * l * ch.b + ch.k2 - 0.5 * l * a * I;
      return "needs M < l b/2 + K2 - l alpha I_rho/2 = " + num(bound) + ", or K2 > " + num(ch.k2 + M - bound);
    }
    if (id == "(B2)") return "needs K2 > M + alpha m - l^2 b/2 = " + num(M + a * m - 0.5 * l2 * ch.b) + ", or M < d_c - alpha m = " + num(d - a * m);
    if (id == "(4.8)" || id == "P>0") {
      const double len = id == "P>0" ? l : 1.0;
      if (C <= 0.0) return "C = sigma_C c = " + num(C) + " <= 0: no alpha satisfies it";
      return "needs alpha < 2 sqrt(C / (" + std::string(id == "P>0" ? "l " : "") + "I_rho)) = " + num(2.0 * std::sqrt(C / (len * I)));
    }
    if (id == "(4.7)") {
      // Linear in K1 with slope alpha (-l alpha I_rho / 2 - M) < 0: holds iff K1 < K1max.
      const double g46 = 0.5 * l * ch.b - 0.5 * l * a * I + ch.k2 - M;
      const double k1max = (g46 * (0.5 * l * C - M) + l * C * (0.5 * l * ch.b + ch.k2)) / (0.5 * l * a * I + M);
      if (k1max <= 0.0) return "no K1 >= 0 satisfies it at this alpha (the printed (4.7) falls as K1 grows)";
      return "needs K1 < " + num(k1max) + " (the printed (4.7) falls as K1 grows)";
    }
    if (id == "(B1)") return "needs K1 > sigma_C l^2 c/2 + alpha^2 m = " + num(ch.sigma_c * 0.5 * l2 * ch.c + a * a * m);
    if (id == "(B3)") {
      const double b2 = d - a * m - M, q = 0.5 * (a * d + M * (1.0 + a));
      if (b2 <= 0.0) return "needs (B2) first";
      return "needs K1 > sigma_C l^2 c/2 + M + q^2 / (alpha (d_c - alpha m - M)) = " +
             num(ch.sigma_c * 0.5 * l2 * ch.c + M + q * q / (a * b2)) + " at this alpha and K2";
    }
  }
  return "";
}

}  // namespace

FailureExplanation explain_failure(CertificateVariant v, const CertificateChannel& ch, const CertificatePoint& closest,
                                   const std::vector<CertificatePoint>& grid_points) {
  FailureExplanation e;
  const InequalityValue& w = closest.binding();
  e.binding_id = w.id;
  e.alpha = closest.alpha;
  e.margin = w.margin();
  e.relative_margin = w.relative_margin();
  for (const auto& q : closest.inequalities) {
    if (!q.defining) continue;
    bool ever = false;
    for (const auto& pt : grid_points) {
      for (const auto& r : pt.inequalities) ever = ever || (r.id == q.id && r.holds());
    }
    if (!ever) e.never_hold.push_back(q.id);
  }
  e.fix = fix_for(w.id, v, ch, closest.alpha);
  e.text = std::string(to_string(v)) + " fails at every alpha of the grid.";
  if (!e.never_hold.empty()) {
    e.text += " Never satisfied:";
    for (const auto& id : e.never_hold) e.text += " " + id;
    e.text += ".";
  }
  e.text += " Closest to feasibility at alpha = " + num(e.alpha) + ", where " + w.id + " " + w.formula + " misses by " +
            num(-e.margin) + " (relative " + num(e.relative_margin) + ").";
  if (!e.fix.empty()) e.text += " For that inequality alone (necessary, not sufficient): " + e.fix + ".";
  return e;
}

}  // namespace tentacle::internal
