#pragma once
/// \file gain_synthesis.hpp
/// Gain synthesis against the corrected certificates (spec §7.2, §7.4): the smallest gains (k1, k2)
/// for which (C1)-(C3) (Theorem 1) or (B1)-(B3) (Theorem 2) hold with decay rate
/// gamma = lambda_min(Q) / lambda_max(P) >= the requested one, for the channel's plant and bound M.
///
/// Ordering: "smallest" means the minimum of k1 + k2, the plain sum of the SI numbers (k1 and k2 have
/// different units, so this is a convention: one unit of stiffness gain costs as much as one unit of
/// damping gain). Ties are impossible in practice (the optimum of a linear cost over the certified set).
///
/// Method. For a fixed alpha, h(k) = lambda_min(Q(k)) - gamma lambda_max(P(k)) is concave in k = (k1, k2)
/// (Q is affine in k; P is constant (Theorem 1) or affine in K1 (Theorem 2), so lambda_max(P) is convex),
/// hence the certified set {k >= 0 : h(k) >= 0, P(k) > 0} is convex and the least T = k1 + k2 on it is found
/// by bisection on T, with a golden-section maximisation of min(h, lambda_min(P)) along the segment
/// k1 + k2 = T as the inner test. The outer minimisation over alpha uses a log grid (1e-4..1e4, 50 per
/// decade) and a golden refinement between the neighbouring grid points. The returned gains are the
/// feasible end of the bisection, verified to satisfy the conditions at `alpha` with
/// gamma >= requested * (1 + 1e-9).
///
/// Upper bound on gamma, whatever the gains (derived here; spec §7 does not state it):
///   - Theorem 1 corrected. For u = (alpha, 1), u^T Q u does not depend on k1, k2:
///       lambda_min(Q) <= u^T Q u / |u|^2 = alpha (S - alpha^2 I_rho - 2 M (1 + alpha)) / (1 + alpha^2) =: L(alpha),
///     and P does not depend on the gains, so gamma <= gamma_sup = max_alpha L(alpha) / lambda_max(P(alpha)).
///     L(alpha) is also the limit of lambda_min(Q) as k2 -> infinity with k1 = alpha k2 + const, so gamma_sup
///     is the supremum (not attained). Any gains at all need S - 2M > 0 (L > 0 for some alpha).
///     Section 5 plant (S = 68.315): gamma_sup = 0.2363 (M = 10, alpha 0.668), 0.4709 (M = 1), 0.4999 (M = 0.0032).
///   - Theorem 2 corrected. For u = (1, 1/alpha), the K2 terms of u^T Q u cancel:
///       lambda_min(Q) <= alpha (k_c - alpha^2 m - 2 M (1 + alpha)) / (1 + alpha^2), and lambda_max(P) >= k_c,
///     so gamma < alpha / (1 + alpha^2) <= 1/2 for all gains and every M; 1/2 is approached as
///     K1 ~ K2 -> infinity at alpha = 1, so gamma_sup = 1/2 (not attained).

#include <string>
#include <utility>

#include "tentacle/control/gain_certificate.hpp"

namespace tentacle {

struct SynthesisOptions {
  AlphaGrid grid{1.0e-4, 1.0e4, 50};  ///< outer alpha grid
  double max_gain_sum = 1.0e9;        ///< k1 + k2 above this is not searched
};

struct GainSynthesis {
  CertificateVariant variant = CertificateVariant::kTheorem1Corrected;
  double gamma_requested = 0.0;  ///< 1/s
  bool found = false;
  double k1 = 0.0;               ///< found: the certified gains (units as in CertificateChannel)
  double k2 = 0.0;
  double alpha = 0.0;            ///< found: an alpha at which the conditions hold with gamma >= requested
  double gamma = 0.0;            ///< found: gamma at (k1, k2, alpha), 1/s
  double gamma_supremum = 0.0;   ///< sup of gamma over all gains (header comment), 1/s
  double gamma_supremum_alpha = 0.0;  ///< the alpha attaining it (Theorem 2: 1)
  std::string ordering = "minimum k1 + k2";
  std::string reason;            ///< !found: why no gains exist (or were not found below max_gain_sum)
};

/// Synthesises gains for the corrected variant `v` (kTheorem1Corrected or kTheorem2Corrected) and the
/// plant, l and M of `ch` (its k1, k2 are ignored). Throws std::invalid_argument for a printed variant or
/// gamma <= 0 / not finite, InputError for invalid `ch`.
GainSynthesis synthesize_gains(CertificateVariant v, const CertificateChannel& ch, double gamma,
                               const SynthesisOptions& options = {});

/// gamma_sup of the header comment and the alpha attaining it (Theorem 1: 0 when S - 2M <= 0).
std::pair<double, double> gamma_supremum(CertificateVariant v, const CertificateChannel& ch,
                                         const AlphaGrid& grid = {});

}  // namespace tentacle
