#pragma once
/// \file gain_certificate.hpp
/// Gain certificates of Theorems 1 and 2 (spec §7): for one channel's plant coefficients, gains and
/// uncertainty bound M, scan the Lyapunov parameter alpha and report where the theorem's inequalities
/// hold, the best decay rate, and why they fail when they do.
///
/// Four variants (spec §7.1-§7.4):
///   - kTheorem1Printed:   (4.3), (4.4), (A2.2) as printed (typos fixed: "alpha I" = alpha I_rho).
///   - kTheorem1Corrected: (C1)-(C3), derived from the same V and P with the M terms in the
///                         conservative direction. Use this one for any claim.
///   - kTheorem2Printed:   (4.6)-(4.8) as printed. The paper gives no Q, so there is no decay rate.
///   - kTheorem2Corrected: (B1)-(B3) for the closed loop of (3.47) under law (4.5) (spec §6.2).
///
/// Reduced models (spec §5, §6), one scalar channel each, x the error:
///   - Theorem 1 (3.16) + (4.2):  I_rho x'' + (b + k2) x' + (S + k1) x = -Delta h,  S = EI Lambda - sigma_C c.
///     x = Delta omega~ (weighted angle error, rad), z = (x', x).
///   - Theorem 2 (3.47) + (4.5):  m e'' + d_c e' + k_c e = -Delta h_l, with m = l^2 I_rho / 2,
///     d_c = l^2 b / 2 + K2, k_c = K1 - sigma_C l^2 c / 2; e = Delta kappa' (rad/m^2), z = (e', e).
/// Assumption 1 is read as |Delta h| <= M (|x| + |x'|) (spec §7.5).
///
/// Decay rate. With V = 1/2 z^T P z and V' <= -z^T Q z (the corrected variants prove this, with P, Q as
/// reported), gamma = lambda_min(Q) / lambda_max(P) gives
///     V(t) <= V(0) exp(-2 gamma t)   and   |z(t)| <= sqrt(lambda_max(P) / lambda_min(P)) exp(-gamma t) |z(0)|.
/// (A2.9) writes V' <= -gamma V: true but a factor 2 weaker (spec §7). For the printed Theorem 1 the same
/// formula is evaluated with the printed Q (A2.8), whose M terms are not conservative (spec §7.1): its gamma
/// is what the paper would claim, not a guarantee.
///
/// Procedure (spec §7): alpha on a logarithmic grid from 1e-4 to 1e4 (100 points per decade), feasible
/// runs of grid points turned into intervals whose edges are refined by bisection (relative error
/// < 1e-12), alpha* = argmax gamma refined by golden section between the neighbouring grid points.
/// A feasible window narrower than one grid step (2.3 % in alpha) is found only when it lies next to the
/// grid point closest to feasibility (that point is refined by golden section); others can be missed, and
/// the report then says "no feasible alpha on the grid". It never reports an infeasible alpha as feasible.
///
/// Inequalities (ids as in the report; S = EI Lambda - sigma_C c; m, d_c, k_c as above; C = sigma_C c):
///   Theorem 1 printed   (4.3)  b + k2 - alpha I_rho > 0
///                       (4.4)  alpha (b + k2 - alpha I_rho)(S + k1) - (alpha b + k1 + alpha k2 - M (1 + alpha))^2 / 4 > 0
///                       (A2.2) 4 I_rho S - alpha^2 > 0
///                       P>0    S - alpha^2 I_rho > 0  (P (A2.4) > 0; reported, replaces (A2.2) in with_p_condition)
///     P = [[I_rho, alpha I_rho], [alpha I_rho, S]],  Q (A2.8) = [[b + k2 - alpha I_rho, q12], [q12, alpha (S + k1)]],
///     q12 = (alpha b + k1 + alpha k2 - M (1 + alpha)) / 2.
///   Theorem 1 corrected (C1) S - alpha^2 I_rho > 0
///                       (C2) b + k2 - alpha I_rho - M > 0
///                       (C3) (b + k2 - alpha I_rho - M) alpha (S + k1 - M) - q^2 > 0,  q = (k1 + alpha (b + k2) + M (1 + alpha)) / 2
///     P as above,  Q_c = [[b + k2 - alpha I_rho - M, -q], [-q, alpha (S + k1 - M)]].
///   Theorem 2 printed   (4.6) l b/2 - l alpha I_rho/2 + K2 - M > 0
///                       (4.7) alpha (l b/2 - l alpha I_rho/2 + K2 - M)(l C/2 - M + K1) - alpha (K1 - l C)(l b/2 + K2) > 0
///                       (4.8) 4 C - alpha^2 I_rho > 0
///                       P>0   4 C - alpha^2 l I_rho > 0  (P (A3.7) > 0; equals (4.8) at l = 1)
///     P (A3.7) = [[l I_rho / 2, alpha l I_rho / 4], [alpha l I_rho / 4, C / 2]]; no Q, no gamma.
///   Theorem 2 corrected (B1) k_c - alpha^2 m > 0
///                       (B2) d_c - alpha m - M > 0
///                       (B3) (d_c - alpha m - M) alpha (k_c - M) - q^2 > 0,  q = (alpha d_c + M (1 + alpha)) / 2
///     P = [[m, alpha m], [alpha m, k_c]],  Q = [[d_c - alpha m - M, -q], [-q, alpha (k_c - M)]].

#include <complex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "tentacle/core/diagnostics.hpp"

namespace tentacle {

/// Inputs of one channel (theta or q) of one phase. SI units.
struct CertificateChannel {
  double I_rho = 1.0e-3;  ///< rotational inertia density, kg m, > 0
  double EI = 0.1;        ///< bending stiffness, N m^2, > 0
  double b = 0.06;        ///< viscous damping, N s/rad, >= 0
  double c = 8.5e-2;      ///< magnitude of the C coefficient, N/rad, >= 0
  int sigma_c = +1;       ///< sign of the C term in (3.1), spec §3.1: +1 (paper) or -1 (restoring)
  double Lambda = 684.0;  ///< pi^2 / w^2 of the sensor weight (3.12), 1/m^2, > 0 (Theorem 1 only)
  double l = 1.0;         ///< length of the moving part, m, > 0 (Theorem 2 only)
  /// Gains. Theorem 1: k1 in the units of S (N/rad), k2 in those of b (N s/rad).
  /// Theorem 2: K1 in N m^2/rad, K2 in N m^2 s/rad (the ones of l^2 c / 2 and l^2 b / 2). >= 0.
  double k1 = 20.0;
  double k2 = 8.0;
  double M = 10.0;        ///< uncertainty bound of Assumption 1, >= 0
};

/// Every problem of `ch` as "prefix.field = value: rule" (prefix "" gives bare field names).
Diagnostics validate_certificate_channel(const CertificateChannel& ch, const std::string& prefix = "");

enum class CertificateVariant { kTheorem1Printed, kTheorem1Corrected, kTheorem2Printed, kTheorem2Corrected };

/// "theorem1_printed", "theorem1_corrected", "theorem2_printed", "theorem2_corrected".
std::string_view to_string(CertificateVariant v);
/// True for the two corrected variants (the ones the exit status and the synthesis use).
bool is_corrected(CertificateVariant v);
/// 1 or 2.
int theorem_of(CertificateVariant v);

/// One inequality "lhs > rhs" evaluated at one alpha.
struct InequalityValue {
  std::string id;        ///< paper label: "(4.3)", "(A2.2)", "(C2)", "(B3)", or "P>0" for the P condition
  std::string formula;   ///< the inequality in words, e.g. "b + k2 - alpha I_rho - M > 0"
  double lhs = 0.0;      ///< left-hand side (the inequality holds iff lhs > rhs)
  double rhs = 0.0;      ///< right-hand side
  /// Part of the variant's own feasible set. False only for the printed variants' P condition
  /// (reported beside (A2.2) / (4.8), spec §7.1 and §7.3, and used by `with_p_condition`).
  bool defining = true;
  /// Replaces the printed P condition ((A2.2) / (4.8)) in the `with_p_condition` set.
  bool p_condition = false;
  /// 0: a sign or diagonal condition ((4.3), (A2.2), (C1), (C2), (4.6), (4.8), (B1), (B2), P>0);
  /// 1: a determinant condition ((4.4), (C3), (4.7), (B3)) that is only meaningful once the tier-0 ones
  /// hold. Failures are explained by the lowest failing tier.
  int tier = 0;

  [[nodiscard]] bool holds() const { return lhs > rhs; }
  /// lhs - rhs: positive when it holds, the amount missing when it fails.
  [[nodiscard]] double margin() const { return lhs - rhs; }
  /// (lhs - rhs) / (|lhs| + |rhs|) in [-1, 1] (0 when both vanish): compares inequalities of different units.
  [[nodiscard]] double relative_margin() const;
};

/// Everything a variant defines at one alpha.
struct CertificatePoint {
  double alpha = 0.0;
  std::vector<InequalityValue> inequalities;  ///< all of the variant's inequalities, in paper order
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();           ///< Lyapunov matrix on z = (x', x)
  Eigen::Vector2d P_eigenvalues = Eigen::Vector2d::Zero();  ///< ascending
  std::optional<Eigen::Matrix2d> Q;            ///< absent for kTheorem2Printed (no Q in the paper)
  std::optional<Eigen::Vector2d> Q_eigenvalues;  ///< ascending
  /// lambda_min(Q) / lambda_max(P), 1/s, present only when P > 0 and Q > 0.
  std::optional<double> gamma;

  /// True when every defining inequality holds (p_set: the P condition replaces the printed one).
  [[nodiscard]] bool feasible(bool p_set = false) const;
  /// The smallest relative margin among the inequalities of the set: > 0 iff feasible.
  [[nodiscard]] double worst_relative_margin(bool p_set = false) const;
  /// The inequality that attains worst_relative_margin().
  [[nodiscard]] const InequalityValue& worst(bool p_set = false) const;
  /// How close to feasible: worst_relative_margin() when feasible; otherwise the worst relative margin
  /// among the failing inequalities of the lowest failing tier, minus 2 per failing inequality beyond
  /// the first (so fewer failures always rank closer). Continuous within each failure pattern.
  [[nodiscard]] double closeness(bool p_set = false) const;
  /// The inequality to blame: worst() when feasible, else the failing one that sets closeness().
  [[nodiscard]] const InequalityValue& binding(bool p_set = false) const;
};

/// Evaluates variant `v` at one alpha > 0 (throws std::invalid_argument for alpha <= 0 or not finite;
/// throws InputError when `ch` is invalid).
CertificatePoint evaluate_certificate(CertificateVariant v, const CertificateChannel& ch, double alpha);

/// An open interval of feasible alpha. An edge at the grid end is reported as the grid end itself
/// and flagged: the set may continue beyond it.
struct AlphaInterval {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_at_grid_end = false;  ///< lo == alpha_min: the set may extend below it
  bool hi_at_grid_end = false;  ///< hi == alpha_max: the set may extend above it
};

/// The result of one alpha scan for one set of inequalities.
struct AlphaScan {
  std::vector<AlphaInterval> feasible;  ///< disjoint, ascending; empty: infeasible on the grid
  /// The reported point. Feasible set with a decay rate: alpha* = argmax gamma. Feasible set without one
  /// (printed Theorem 2): the most robust alpha (largest worst relative margin). Empty set: the alpha
  /// closest to feasibility (largest CertificatePoint::closeness()).
  CertificatePoint at;
  [[nodiscard]] bool holds() const { return !feasible.empty(); }
};

/// Why a variant fails everywhere, and what would fix it (all numbers at `alpha`).
struct FailureExplanation {
  std::string binding_id;                ///< CertificatePoint::binding() at `alpha`
  double alpha = 0.0;                    ///< the alpha closest to feasibility
  double margin = 0.0;                   ///< its lhs - rhs (< 0)
  double relative_margin = 0.0;          ///< its relative margin (< 0)
  std::vector<std::string> never_hold;   ///< defining inequalities that hold at no grid alpha
  std::string fix;                       ///< what would make the binding inequality hold, with numbers
  std::string text;                      ///< one human paragraph combining the above
};

struct CertificateReport {
  CertificateVariant variant = CertificateVariant::kTheorem1Corrected;
  CertificateChannel inputs;
  AlphaScan scan;                          ///< the variant's own inequalities
  /// Printed variants only: the same scan with the printed P condition ((A2.2) / (4.8)) replaced by
  /// P > 0 of the printed P ((A2.4) / (A3.7)); spec §7.1: they differ.
  std::optional<AlphaScan> with_p_condition;
  std::optional<FailureExplanation> failure;  ///< present iff !scan.holds()

  [[nodiscard]] bool holds() const { return scan.holds(); }
};

/// The alpha grid of the scan (log-uniform, both ends included).
struct AlphaGrid {
  double alpha_min = 1.0e-4;
  double alpha_max = 1.0e4;
  int points_per_decade = 100;
  /// The grid points, ascending. Throws std::invalid_argument for a malformed grid.
  [[nodiscard]] std::vector<double> points() const;
};

/// Scans variant `v` for the inputs `ch` (throws InputError when invalid).
CertificateReport certify(CertificateVariant v, const CertificateChannel& ch, const AlphaGrid& grid = {});

/// S = EI Lambda - sigma_C c, the effective stiffness of the Theorem 1 reduced model (spec §7), N/rad.
double theorem1_stiffness(const CertificateChannel& ch);

/// The reduced closed loop  mass x'' + damping x' + stiffness x = 0  and its two poles.
struct ReducedPoles {
  double mass = 0.0;
  double damping = 0.0;
  double stiffness = 0.0;
  /// Roots of mass s^2 + damping s + stiffness, 1/s; `slow` has the larger real part.
  std::complex<double> slow;
  std::complex<double> fast;
  [[nodiscard]] bool stable() const { return slow.real() < 0.0; }
};

/// Theorem 1 (spec §6.1): I_rho, b + k2, S + k1.  Theorem 2 (spec §6.2): l^2 I_rho/2, l^2 b/2 + K2,
/// K1 - sigma_C l^2 c/2. Computed with the cancellation-free quadratic formula.
ReducedPoles reduced_poles(int theorem, const CertificateChannel& ch);

}  // namespace tentacle
