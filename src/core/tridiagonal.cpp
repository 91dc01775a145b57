#include "tentacle/core/tridiagonal.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace tentacle {

bool Tridiagonal::factor(const Eigen::VectorXd& lower, const Eigen::VectorXd& diag,
                         const Eigen::VectorXd& upper) {
  const Eigen::Index n = diag.size();
  if (lower.size() != n || upper.size() != n)
    throw std::invalid_argument("Tridiagonal::factor: lower/upper have sizes " + std::to_string(lower.size()) +
                                "/" + std::to_string(upper.size()) + ", expected " + std::to_string(n));
  lower_ = lower;
  diag_ = diag;
  upper_ = upper;
  cprime_.resize(n);
  inv_pivot_.resize(n);
  ok_ = false;
  // forward elimination: pivot_i = d_i - l_i c'_{i-1}
  double c_prev = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double pivot = diag(i) - (i > 0 ? lower(i) * c_prev : 0.0);
    if (pivot == 0.0 || !std::isfinite(pivot)) return false;
    inv_pivot_(i) = 1.0 / pivot;
    c_prev = (i + 1 < n ? upper(i) : 0.0) * inv_pivot_(i);
    cprime_(i) = c_prev;
  }
  ok_ = true;
  return true;
}

void Tridiagonal::solve_in_place(Eigen::Ref<Eigen::VectorXd> x) const {
  const Eigen::Index n = diag_.size();
  if (x.size() != n)
    throw std::invalid_argument("Tridiagonal::solve_in_place: rhs has size " + std::to_string(x.size()) +
                                ", expected " + std::to_string(n));
  // forward sweep, then back substitution
  x(0) *= inv_pivot_(0);
  for (Eigen::Index i = 1; i < n; ++i) x(i) = (x(i) - lower_(i) * x(i - 1)) * inv_pivot_(i);
  for (Eigen::Index i = n - 2; i >= 0; --i) x(i) -= cprime_(i) * x(i + 1);
}

void Tridiagonal::multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const {
  const Eigen::Index n = diag_.size();
  for (Eigen::Index i = 0; i < n; ++i) {
    double v = diag_(i) * x(i);
    if (i > 0) v += lower_(i) * x(i - 1);
    if (i + 1 < n) v += upper_(i) * x(i + 1);
    y(i) = v;
  }
}

}  // namespace tentacle
