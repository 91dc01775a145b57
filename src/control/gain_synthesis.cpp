// Gain synthesis on the corrected certificates: min k1 + k2 subject to gamma >= requested
// (see gain_synthesis.hpp for the convexity argument and the gamma bounds).
#include "tentacle/control/gain_synthesis.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <tuple>

#include "certificate_internal.hpp"

namespace tentacle {

namespace {

using internal::evaluate_unchecked;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHeadroom = 1.0e-9;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

// Theorem 1: L(alpha) / lambda_max(P(alpha)), the gain-independent bound on gamma.
double theorem1_bound(const CertificateChannel& ch, double a) {
  const double S = theorem1_stiffness(ch);
  const double L = a * (S - a * a * ch.I_rho - 2.0 * ch.M * (1.0 + a)) / (1.0 + a * a);
  Eigen::Matrix2d P;
  P << ch.I_rho, a * ch.I_rho, a * ch.I_rho, S;
  return L / internal::symmetric_eigenvalues(P)(1);
}

struct Problem {
  CertificateVariant v;
  CertificateChannel ch;  // gains overwritten per evaluation
  double gamma;           // target, with headroom

  // min(h, lambda_min(P)) at gains (k1, k2): >= 0 iff certified with gamma >= target.
  double phi(double a, double k1, double k2) {
    ch.k1 = k1;
    ch.k2 = k2;
    const CertificatePoint pt = evaluate_unchecked(v, ch, a, false);
    const double h = (*pt.Q_eigenvalues)(0) - gamma * pt.P_eigenvalues(1);
    return std::min(h, pt.P_eigenvalues(0));
  }

  // Is some k with k1 + k2 = T certified? Stores the witness k1 in *k1_out.
  bool feasible(double a, double T, double* k1_out) {
    if (T <= 0.0) {
      *k1_out = 0.0;
      return phi(a, 0.0, 0.0) >= 0.0;
    }
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double lo = 0.0, hi = T, x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
    double f1 = phi(a, x1, T - x1), f2 = phi(a, x2, T - x2);
    for (int i = 0; i < 200 && hi - lo > 1e-15 * T; ++i) {
      if (f1 >= 0.0 || f2 >= 0.0) break;
      if (f1 < f2) {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + r * (hi - lo), f2 = phi(a, x2, T - x2);
      } else {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - r * (hi - lo), f1 = phi(a, x1, T - x1);
      }
    }
    // The segment ends are candidates too (the maximum of a concave function may sit there).
    const double cand[4] = {x1, x2, 0.0, T};
    for (double k1 : cand) {
      if (phi(a, k1, T - k1) >= 0.0) {
        *k1_out = k1;
        return true;
      }
    }
    return false;
  }

  // The least certified k1 + k2 at this alpha (inf if none up to t_max), with its witness.
  double least_sum(double a, double t_max, double* k1_out) {
    if (feasible(a, 0.0, k1_out)) return 0.0;
    double hi = 1.0, k1 = 0.0;
    while (!feasible(a, hi, &k1)) {
      if (hi > t_max) return kInf;
      hi *= 4.0;
    }
    double lo = hi > 1.0 ? hi / 4.0 : 0.0, k1_hi = k1;
    while (hi - lo > 1e-10 * hi) {
      const double mid = 0.5 * (lo + hi);
      if (feasible(a, mid, &k1)) {
        hi = mid;
        k1_hi = k1;
      } else {
        lo = mid;
      }
    }
    *k1_out = k1_hi;
    return hi;
  }

  // Cheap exact or necessary rejections before any search.
  bool can_reach(double a) const {
    if (theorem_of(v) == 1) return theorem1_bound(ch, a) > gamma;
    return a / (1.0 + a * a) > gamma;
  }
};

}  // namespace

std::pair<double, double> gamma_supremum(CertificateVariant v, const CertificateChannel& ch, const AlphaGrid& grid) {
  if (!is_corrected(v)) throw std::invalid_argument("gamma_supremum: expected a corrected variant, got " + std::string(to_string(v)));
  if (auto d = validate_certificate_channel(ch); !d.ok()) throw InputError(d);
  if (theorem_of(v) == 2) return {0.5, 1.0};
  const auto alphas = grid.points();
  std::size_t best = 0;
  for (std::size_t j = 1; j < alphas.size(); ++j) {
    if (theorem1_bound(ch, alphas[j]) > theorem1_bound(ch, alphas[best])) best = j;
  }
  const double lo = alphas[best == 0 ? 0 : best - 1], hi = alphas[std::min(best + 1, alphas.size() - 1)];
  double a = internal::golden_max_log([&](double x) { return theorem1_bound(ch, x); }, lo, hi);
  if (theorem1_bound(ch, a) < theorem1_bound(ch, alphas[best])) a = alphas[best];
  const double g = theorem1_bound(ch, a);
  return g > 0.0 ? std::pair{g, a} : std::pair{0.0, 0.0};
}

GainSynthesis synthesize_gains(CertificateVariant v, const CertificateChannel& ch, double gamma,
                               const SynthesisOptions& options) {
  if (!is_corrected(v)) {
    throw std::invalid_argument("synthesize_gains: expected theorem1_corrected or theorem2_corrected, got " +
                                std::string(to_string(v)));
  }
  if (!(gamma > 0.0) || !std::isfinite(gamma)) {
    throw std::invalid_argument("synthesize_gains: expected gamma > 0 and finite, got " + format_number(gamma));
  }
  if (auto d = validate_certificate_channel(ch); !d.ok()) throw InputError(d);

  GainSynthesis out;
  out.variant = v;
  out.gamma_requested = gamma;
  std::tie(out.gamma_supremum, out.gamma_supremum_alpha) = gamma_supremum(v, ch, options.grid);

  Problem pb{v, ch, gamma * (1.0 + kHeadroom)};
  const auto alphas = options.grid.points();
  double best_T = kInf, best_a = 0.0, best_k1 = 0.0;
  std::size_t best_j = 0;
  for (std::size_t j = 0; j < alphas.size(); ++j) {
    const double a = alphas[j];
    double k1 = 0.0;
    if (!pb.can_reach(a)) continue;
    // Prune: an alpha that cannot beat the best sum so far is skipped with one feasibility test.
    if (best_T < kInf && !pb.feasible(a, best_T, &k1)) continue;
    const double T = pb.least_sum(a, std::min(best_T, options.max_gain_sum), &k1);
    if (T < best_T) best_T = T, best_a = a, best_k1 = k1, best_j = j;
  }
  if (best_T < kInf) {
    // Golden refinement of the least sum between the neighbouring grid points.
    const double lo = alphas[best_j == 0 ? 0 : best_j - 1], hi = alphas[std::min(best_j + 1, alphas.size() - 1)];
    const double a = internal::golden_max_log(
        [&](double x) {
          double k1 = 0.0;
          return pb.can_reach(x) ? -pb.least_sum(x, best_T, &k1) : -kInf;
        },
        lo, hi, 60);
    double k1 = 0.0;
    const double T = pb.can_reach(a) ? pb.least_sum(a, best_T, &k1) : kInf;
    if (T < best_T) best_T = T, best_a = a, best_k1 = k1;
  }
  if (best_T == kInf) {
    const bool t1 = theorem_of(v) == 1;
    const double S = theorem1_stiffness(ch);
    if (t1 && S <= 0.0) {
      out.reason = "no gains certify any decay: S = EI Lambda - sigma_C c = " + num(S) +
                   " <= 0, so (C1) S - alpha^2 I_rho > 0 fails for every alpha; it needs sigma_C c < EI Lambda = " +
                   num(ch.EI * ch.Lambda);
    } else if (t1 && S - 2.0 * ch.M <= 0.0) {
      out.reason = "no gains certify any decay at M = " + num(ch.M) +
                   ": (C1)-(C3) need S - alpha^2 I_rho - 2 M (1 + alpha) > 0 for some alpha, i.e. M < S / 2 = " +
                   num(0.5 * S);
    } else if (gamma >= out.gamma_supremum) {
      out.reason = "gamma = " + num(gamma) + " 1/s is at or above gamma_sup = " + num(out.gamma_supremum) +
                   " 1/s, the most the corrected Theorem " + std::string(t1 ? "1" : "2") +
                   " certificate gives with any gains: " +
                   (t1 ? "along u = (alpha, 1) the Rayleigh quotient of Q does not depend on k1, k2, so lambda_min(Q) "
                         "<= alpha (S - alpha^2 I_rho - 2 M (1 + alpha)) / (1 + alpha^2) while P is fixed; gamma_sup "
                         "(at alpha = " + num(out.gamma_supremum_alpha) + ") is approached only as k1 = alpha k2 grows "
                         "without bound"
                       : "along u = (1, 1/alpha) the K2 terms of u^T Q u cancel and lambda_max(P) >= k_c, so gamma < "
                         "alpha / (1 + alpha^2) <= 1/2; 1/2 is approached only as K1 ~ K2 grow without bound at alpha = 1");
    } else {
      out.reason = "no certified gains with k1 + k2 <= " + num(options.max_gain_sum) + ": gamma = " + num(gamma) +
                   " 1/s is close to the supremum " + num(out.gamma_supremum) +
                   " 1/s, which is approached only as the gains grow without bound";
    }
    return out;
  }
  out.found = true;
  out.alpha = best_a;
  out.k1 = best_k1;
  out.k2 = best_T - best_k1;
  CertificateChannel c = ch;
  c.k1 = out.k1;
  c.k2 = out.k2;
  const CertificatePoint pt = evaluate_unchecked(v, c, best_a);
  out.gamma = pt.gamma.value_or(0.0);
  if (!pt.feasible() || out.gamma < gamma) {
    out.found = false;
    out.reason = "numerical failure: the witness k1 = " + num(out.k1) + ", k2 = " + num(out.k2) + " at alpha = " +
                 num(best_a) + " fails its own check (gamma = " + num(out.gamma) + ")";
  }
  return out;
}

}  // namespace tentacle
