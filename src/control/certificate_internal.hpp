#pragma once
// Private helpers shared by the gain-certificate sources (not installed).

#include <functional>
#include <string>
#include <vector>

#include "tentacle/control/gain_certificate.hpp"

namespace tentacle::internal {

/// evaluate_certificate without the input checks (callers have validated once). With
/// with_inequalities = false only P, Q, their eigenvalues and gamma are filled (for inner loops).
CertificatePoint evaluate_unchecked(CertificateVariant v, const CertificateChannel& ch, double alpha,
                                    bool with_inequalities = true);

/// Adds "field = v: must be finite / > 0 (strict) / >= 0" to d when v breaks the rule.
void require_number(Diagnostics& d, const std::string& field, double v, bool strict);

/// Ascending eigenvalues of a symmetric 2x2 matrix.
Eigen::Vector2d symmetric_eigenvalues(const Eigen::Matrix2d& A);

/// "(A2.2)" and "(4.8)": the printed P conditions that `with_p_condition` replaces by P > 0.
bool is_printed_p_condition(const std::string& id);

/// Golden-section maximisation of f on [lo, hi] in log(alpha) (f unimodal there); returns the argmax.
double golden_max_log(const std::function<double(double)>& f, double lo, double hi, int iterations = 100);

/// Explanation of a variant that holds at no grid alpha; `closest` is the point closest to feasibility,
/// `grid_points` every grid evaluation (to find inequalities that never hold).
FailureExplanation explain_failure(CertificateVariant v, const CertificateChannel& ch, const CertificatePoint& closest,
                                   const std::vector<CertificatePoint>& grid_points);

}  // namespace tentacle::internal
