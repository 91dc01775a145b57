#include "tentacle/control/gain_certificate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "certificate_internal.hpp"

namespace tentacle {

namespace internal {

void require_number(Diagnostics& d, const std::string& field, double v, bool strict) {
  if (!std::isfinite(v)) {
    d.add(field, format_number(v), "must be finite");
  } else if (strict ? !(v > 0.0) : !(v >= 0.0)) {
    d.add(field, format_number(v), strict ? "must be > 0" : "must be >= 0");
  }
}

}  // namespace internal

Diagnostics validate_certificate_channel(const CertificateChannel& ch, const std::string& prefix) {
  Diagnostics d;
  const std::string p = prefix.empty() ? "" : prefix + ".";
  auto check = [&](const char* name, double v, bool strict) { internal::require_number(d, p + name, v, strict); };
  check("I_rho", ch.I_rho, true);
  check("EI", ch.EI, true);
  check("b", ch.b, false);
  check("c", ch.c, false);
  if (ch.sigma_c != 1 && ch.sigma_c != -1) d.add(p + "sigma_c", std::to_string(ch.sigma_c), "must be +1 or -1");
  check("Lambda", ch.Lambda, true);
  check("l", ch.l, true);
  check("k1", ch.k1, false);
  check("k2", ch.k2, false);
  check("M", ch.M, false);
  return d;
}

std::string_view to_string(CertificateVariant v) {
  switch (v) {
    case CertificateVariant::kTheorem1Printed: return "theorem1_printed";
    case CertificateVariant::kTheorem1Corrected: return "theorem1_corrected";
    case CertificateVariant::kTheorem2Printed: return "theorem2_printed";
    case CertificateVariant::kTheorem2Corrected: return "theorem2_corrected";
  }
  return "unknown";
}

bool is_corrected(CertificateVariant v) {
  return v == CertificateVariant::kTheorem1Corrected || v == CertificateVariant::kTheorem2Corrected;
}

int theorem_of(CertificateVariant v) {
  return (v == CertificateVariant::kTheorem1Printed || v == CertificateVariant::kTheorem1Corrected) ? 1 : 2;
}

double InequalityValue::relative_margin() const {
  const double scale = std::abs(lhs) + std::abs(rhs);
  return scale > 0.0 ? (lhs - rhs) / scale : 0.0;
}

namespace {
bool in_set(const InequalityValue& q, bool p_set) {
  if (!p_set) return q.defining;
  // The P-condition set: every defining inequality except the printed P condition, plus P > 0.
  return q.p_condition || (q.defining && !internal::is_printed_p_condition(q.id));
}
}  // namespace

bool CertificatePoint::feasible(bool p_set) const { return worst_relative_margin(p_set) > 0.0; }

double CertificatePoint::worst_relative_margin(bool p_set) const { return worst(p_set).relative_margin(); }

const InequalityValue& CertificatePoint::binding(bool p_set) const {
  const InequalityValue* w = nullptr;
  for (const auto& q : inequalities) {
    if (!in_set(q, p_set) || q.holds()) continue;
    if (w == nullptr || q.tier < w->tier || (q.tier == w->tier && q.relative_margin() < w->relative_margin())) w = &q;
  }
  return w == nullptr ? worst(p_set) : *w;
}

double CertificatePoint::closeness(bool p_set) const {
  int failing = 0;
  for (const auto& q : inequalities) failing += (in_set(q, p_set) && !q.holds()) ? 1 : 0;
  if (failing == 0) return worst_relative_margin(p_set);
  return binding(p_set).relative_margin() - 2.0 * (failing - 1);
}

const InequalityValue& CertificatePoint::worst(bool p_set) const {
  const InequalityValue* w = nullptr;
  for (const auto& q : inequalities) {
    if (!in_set(q, p_set)) continue;
    // A strict failure (margin <= 0) with relative margin 0 (both sides 0) still counts as failing.
    if (w == nullptr || q.relative_margin() < w->relative_margin() ||
        (q.relative_margin() == w->relative_margin() && !q.holds() && w->holds())) {
      w = &q;
    }
  }
  if (w == nullptr) throw std::logic_error("CertificatePoint::worst: no inequality in the set");
  return *w;
}

namespace internal {

bool is_printed_p_condition(const std::string& id) { return id == "(A2.2)" || id == "(4.8)"; }

Eigen::Vector2d symmetric_eigenvalues(const Eigen::Matrix2d& A) {
  // Closed form for a symmetric 2x2: mean -+ hypot(half difference, off-diagonal).
  const double mean = 0.5 * (A(0, 0) + A(1, 1));
  const double radius = std::hypot(0.5 * (A(0, 0) - A(1, 1)), A(0, 1));
  return {mean - radius, mean + radius};
}

}  // namespace internal

double theorem1_stiffness(const CertificateChannel& ch) { return ch.EI * ch.Lambda - ch.sigma_c * ch.c; }

namespace {

Eigen::Matrix2d sym(double a, double b, double d) {
  Eigen::Matrix2d m;
  m << a, b, b, d;
  return m;
}

// Tier-1 (determinant) conditions are recognised by their label.
// Collects a variant's inequalities (skipped, no strings built, when only the matrices are wanted).
struct Builder {
  CertificatePoint& pt;
  bool with_inequalities;
  void add(const char* id, const char* formula, double lhs, double rhs, bool defining = true, bool p_condition = false) {
    if (!with_inequalities) return;
    const std::string sid = id;
    const int tier = (sid == "(4.4)" || sid == "(C3)" || sid == "(4.7)" || sid == "(B3)") ? 1 : 0;
    pt.inequalities.push_back({sid, formula, lhs, rhs, defining, p_condition, tier});
  }
};

// Theorem 1 as printed, spec §7.1: (4.3), (4.4), (A2.2); P (A2.4), Q (A2.8).
void theorem1_printed(const CertificateChannel& ch, double a, Builder& out) {
  const double S = theorem1_stiffness(ch), I = ch.I_rho;
  const double q11 = ch.b + ch.k2 - a * I;
  const double q12 = 0.5 * (a * ch.b + ch.k1 + a * ch.k2 - ch.M * (1.0 + a));
  out.add("(4.3)", "b + k2 - alpha I_rho > 0", ch.b + ch.k2, a * I);
  out.add("(4.4)", "alpha (b + k2 - alpha I_rho)(S + k1) - (alpha b + k1 + alpha k2 - M (1 + alpha))^2 / 4 > 0",
      a * q11 * (S + ch.k1), q12 * q12);
  out.add("(A2.2)", "4 I_rho S - alpha^2 > 0", 4.0 * I * S, a * a);
  out.add("P>0", "S - alpha^2 I_rho > 0 (P of (A2.4) positive definite; not printed)", S, a * a * I, false, true);
  out.pt.P = sym(I, a * I, S);
  out.pt.Q = sym(q11, q12, a * (S + ch.k1));
}

// Theorem 1 corrected, spec §7.2: (C1)-(C3); P (A2.4), Q_c.
void theorem1_corrected(const CertificateChannel& ch, double a, Builder& out) {
  const double S = theorem1_stiffness(ch), I = ch.I_rho, M = ch.M;
  const double q11 = ch.b + ch.k2 - a * I - M;
  const double q22 = a * (S + ch.k1 - M);
  const double q = 0.5 * (ch.k1 + a * (ch.b + ch.k2) + M * (1.0 + a));
  out.add("(C1)", "S - alpha^2 I_rho > 0", S, a * a * I);
  out.add("(C2)", "b + k2 - alpha I_rho - M > 0", ch.b + ch.k2, a * I + M);
  out.add("(C3)", "(b + k2 - alpha I_rho - M) alpha (S + k1 - M) - (k1 + alpha (b + k2) + M (1 + alpha))^2 / 4 > 0",
      q11 * q22, q * q);
  out.pt.P = sym(I, a * I, S);
  out.pt.Q = sym(q11, -q, q22);
}

// Theorem 2 as printed, spec §7.3: (4.6)-(4.8); P (A3.7); no Q. C = sigma_C c (spec §3.1 Alt.).
void theorem2_printed(const CertificateChannel& ch, double a, Builder& out) {
  const double l = ch.l, I = ch.I_rho, C = ch.sigma_c * ch.c, M = ch.M;
  const double g46 = 0.5 * l * ch.b - 0.5 * l * a * I + ch.k2 - M;
  out.add("(4.6)", "l b / 2 - l alpha I_rho / 2 + K2 - M > 0", 0.5 * l * ch.b + ch.k2, 0.5 * l * a * I + M);
  out.add("(4.7)", "alpha (l b/2 - l alpha I_rho/2 + K2 - M)(l C/2 - M + K1) - alpha (K1 - l C)(l b/2 + K2) > 0",
      a * g46 * (0.5 * l * C - M + ch.k1), a * (ch.k1 - l * C) * (0.5 * l * ch.b + ch.k2));
  out.add("(4.8)", "4 C - alpha^2 I_rho > 0", 4.0 * C, a * a * I);
  out.add("P>0", "4 C - alpha^2 l I_rho > 0 (P of (A3.7) positive definite)", 4.0 * C, a * a * l * I, false, true);
  out.pt.P = sym(0.5 * l * I, 0.25 * a * l * I, 0.5 * C);
}

// Theorem 2 corrected, spec §7.4: (B1)-(B3) on m e'' + d_c e' + k_c e = -Delta h.
void theorem2_corrected(const CertificateChannel& ch, double a, Builder& out) {
  const double l2 = ch.l * ch.l, M = ch.M;
  const double m = 0.5 * l2 * ch.I_rho, d = 0.5 * l2 * ch.b + ch.k2, k = ch.k1 - ch.sigma_c * 0.5 * l2 * ch.c;
  const double q11 = d - a * m - M, q22 = a * (k - M), q = 0.5 * (a * d + M * (1.0 + a));
  out.add("(B1)", "k_c - alpha^2 m > 0", k, a * a * m);
  out.add("(B2)", "d_c - alpha m - M > 0", d, a * m + M);
  out.add("(B3)", "(d_c - alpha m - M) alpha (k_c - M) - (alpha d_c + M (1 + alpha))^2 / 4 > 0", q11 * q22, q * q);
  out.pt.P = sym(m, a * m, k);
  out.pt.Q = sym(q11, -q, q22);
}

}  // namespace

CertificatePoint evaluate_certificate(CertificateVariant v, const CertificateChannel& ch, double alpha) {
  if (!(alpha > 0.0) || !std::isfinite(alpha)) {
    throw std::invalid_argument("evaluate_certificate: expected alpha > 0 and finite, got " + format_number(alpha));
  }
  if (auto d = validate_certificate_channel(ch); !d.ok()) throw InputError(d);
  return internal::evaluate_unchecked(v, ch, alpha);
}

namespace internal {

CertificatePoint evaluate_unchecked(CertificateVariant v, const CertificateChannel& ch, double alpha,
                                    bool with_inequalities) {
  CertificatePoint pt;
  pt.alpha = alpha;
  Builder b{pt, with_inequalities};
  switch (v) {
    case CertificateVariant::kTheorem1Printed: theorem1_printed(ch, alpha, b); break;
    case CertificateVariant::kTheorem1Corrected: theorem1_corrected(ch, alpha, b); break;
    case CertificateVariant::kTheorem2Printed: theorem2_printed(ch, alpha, b); break;
    case CertificateVariant::kTheorem2Corrected: theorem2_corrected(ch, alpha, b); break;
  }
  pt.P_eigenvalues = symmetric_eigenvalues(pt.P);
  if (pt.Q) {
    pt.Q_eigenvalues = symmetric_eigenvalues(*pt.Q);
    if (pt.P_eigenvalues(0) > 0.0 && (*pt.Q_eigenvalues)(0) > 0.0) {
      pt.gamma = (*pt.Q_eigenvalues)(0) / pt.P_eigenvalues(1);
    }
  }
  return pt;
}

}  // namespace internal

ReducedPoles reduced_poles(int theorem, const CertificateChannel& ch) {
  if (theorem != 1 && theorem != 2) {
    throw std::invalid_argument("reduced_poles: expected theorem 1 or 2, got " + std::to_string(theorem));
  }
  if (auto d = validate_certificate_channel(ch); !d.ok()) throw InputError(d);
  ReducedPoles r;
  if (theorem == 1) {
    r.mass = ch.I_rho;
    r.damping = ch.b + ch.k2;
    r.stiffness = theorem1_stiffness(ch) + ch.k1;
  } else {
    const double l2 = ch.l * ch.l;
    r.mass = 0.5 * l2 * ch.I_rho;
    r.damping = 0.5 * l2 * ch.b + ch.k2;
    r.stiffness = ch.k1 - ch.sigma_c * 0.5 * l2 * ch.c;
  }
  const double m = r.mass, d = r.damping, k = r.stiffness;
  const double disc = d * d - 4.0 * m * k;
  std::complex<double> p1, p2;
  if (disc >= 0.0) {
    // q = -(d + sign(d) sqrt(disc)) / 2; roots q / m and k / q (no cancellation).
    const double q = -0.5 * (d + std::copysign(std::sqrt(disc), d));
    p1 = q / m;
    p2 = (q != 0.0) ? k / q : 0.0;
  } else {
    const double re = -d / (2.0 * m), im = std::sqrt(-disc) / (2.0 * m);
    p1 = {re, im};
    p2 = {re, -im};
  }
  if (p1.real() >= p2.real()) {
    r.slow = p1;
    r.fast = p2;
  } else {
    r.slow = p2;
    r.fast = p1;
  }
  return r;
}

}  // namespace tentacle
