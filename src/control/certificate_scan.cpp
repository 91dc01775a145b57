// The alpha scan of spec §7: log grid, feasible runs -> intervals (edges by bisection), alpha* by
// golden section between neighbouring grid points.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "certificate_internal.hpp"
#include "tentacle/control/gain_certificate.hpp"

namespace tentacle {

std::vector<double> AlphaGrid::points() const {
  if (!(alpha_min > 0.0) || !(alpha_max > alpha_min) || !std::isfinite(alpha_max) || points_per_decade < 1) {
    throw std::invalid_argument("AlphaGrid: expected 0 < alpha_min < alpha_max < inf and points_per_decade >= 1, got " +
                                format_number(alpha_min) + ", " + format_number(alpha_max) + ", " +
                                std::to_string(points_per_decade));
  }
  const double l0 = std::log10(alpha_min), l1 = std::log10(alpha_max);
  const int n = std::max(2, static_cast<int>(std::lround((l1 - l0) * points_per_decade)) + 1);
  std::vector<double> a(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) a[static_cast<std::size_t>(i)] = std::pow(10.0, l0 + (l1 - l0) * i / (n - 1));
  a.front() = alpha_min;  // exact ends
  a.back() = alpha_max;
  return a;
}

namespace internal {

double golden_max_log(const std::function<double(double)>& f, double lo, double hi, int iterations) {
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double a = std::log(lo), b = std::log(hi);
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = f(std::exp(x1)), f2 = f(std::exp(x2));
  for (int i = 0; i < iterations && b - a > 1e-15 * std::max(1.0, std::abs(a)); ++i) {
    if (f1 < f2) {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + r * (b - a);
      f2 = f(std::exp(x2));
    } else {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - r * (b - a);
      f1 = f(std::exp(x1));
    }
  }
  return std::exp(f1 >= f2 ? x1 : x2);
}

}  // namespace internal

namespace {

using internal::evaluate_unchecked;
constexpr double kMinusInf = -std::numeric_limits<double>::infinity();

struct Scanner {
  CertificateVariant v;
  const CertificateChannel& ch;
  const std::vector<double>& alphas;
  const std::vector<CertificatePoint>& pts;
  bool p_set;
  bool use_gamma = false;  // objective: gamma when the feasible set has one, else robustness

  bool feasible_at(double a) const { return evaluate_unchecked(v, ch, a).feasible(p_set); }

  // The feasibility edge between an infeasible a_out and a feasible a_in (bisection in log alpha).
  double edge(double a_out, double a_in) const {
    double lo = std::log(a_out), hi = std::log(a_in);
    for (int i = 0; i < 80 && std::abs(hi - lo) > 1e-14; ++i) {
      const double mid = 0.5 * (lo + hi);
      (feasible_at(std::exp(mid)) ? hi : lo) = mid;
    }
    return std::exp(0.5 * (lo + hi));
  }

  double objective(const CertificatePoint& pt) const {
    if (use_gamma) return (pt.feasible(p_set) && pt.gamma) ? *pt.gamma : kMinusInf;
    return pt.closeness(p_set);
  }

  // Golden refinement of `objective` on (lo, hi), kept only if it beats the seed.
  CertificatePoint refine(const CertificatePoint& seed, double lo, double hi) const {
    if (!(hi > lo)) return seed;
    const double shrink = 1e-12;
    const double a = internal::golden_max_log(
        [&](double x) { return objective(evaluate_unchecked(v, ch, x)); }, lo * (1.0 + shrink), hi * (1.0 - shrink));
    CertificatePoint best = evaluate_unchecked(v, ch, a);
    return objective(best) > objective(seed) ? best : seed;
  }

  AlphaScan run() {
    AlphaScan out;
    const std::size_t n = alphas.size();
    std::vector<std::size_t> run_of(n, n);  // index of the interval holding grid point j
    for (std::size_t j = 0; j < n;) {
      if (!pts[j].feasible(p_set)) {
        ++j;
        continue;
      }
      std::size_t k = j;
      while (k + 1 < n && pts[k + 1].feasible(p_set)) ++k;
      AlphaInterval iv;
      iv.lo_at_grid_end = (j == 0);
      iv.hi_at_grid_end = (k == n - 1);
      iv.lo = iv.lo_at_grid_end ? alphas[0] : edge(alphas[j - 1], alphas[j]);
      iv.hi = iv.hi_at_grid_end ? alphas[n - 1] : edge(alphas[k + 1], alphas[k]);
      for (std::size_t i = j; i <= k; ++i) run_of[i] = out.feasible.size();
      out.feasible.push_back(iv);
      j = k + 1;
    }
    // Objective: gamma if any feasible grid point has one.
    for (std::size_t j = 0; j < n; ++j) use_gamma = use_gamma || (pts[j].feasible(p_set) && pts[j].gamma);
    std::size_t best = 0;
    for (std::size_t j = 1; j < n; ++j) {
      if (objective(pts[j]) > objective(pts[best])) best = j;
    }
    const double prev = alphas[best == 0 ? 0 : best - 1], next = alphas[std::min(best + 1, n - 1)];
    if (out.feasible.empty()) {
      // Closest to feasibility; a window narrower than the grid step may turn up here.
      out.at = refine(pts[best], prev, next);
      if (out.at.feasible(p_set)) {
        const double a = out.at.alpha;
        out.feasible.push_back({edge(prev, a), edge(next, a), false, false});
        use_gamma = out.at.gamma.has_value();
        out.at = refine(out.at, out.feasible[0].lo, out.feasible[0].hi);
      }
      return out;
    }
    const AlphaInterval& iv = out.feasible[run_of[best]];
    out.at = refine(pts[best], std::max(prev, iv.lo), std::min(next, iv.hi));
    return out;
  }
};

}  // namespace

CertificateReport certify(CertificateVariant v, const CertificateChannel& ch, const AlphaGrid& grid) {
  if (auto d = validate_certificate_channel(ch); !d.ok()) throw InputError(d);
  const std::vector<double> alphas = grid.points();
  std::vector<CertificatePoint> pts;
  pts.reserve(alphas.size());
  for (double a : alphas) pts.push_back(evaluate_unchecked(v, ch, a));

  CertificateReport rep;
  rep.variant = v;
  rep.inputs = ch;
  rep.scan = Scanner{v, ch, alphas, pts, false}.run();
  if (!is_corrected(v)) rep.with_p_condition = Scanner{v, ch, alphas, pts, true}.run();
  if (!rep.scan.holds()) rep.failure = internal::explain_failure(v, ch, rep.scan.at, pts);
  return rep;
}

}  // namespace tentacle
