#pragma once
/// \file tridiagonal.hpp
/// A factored tridiagonal matrix: O(n) factorisation once, O(n) solves that do not allocate.
///
/// Row i of the matrix is (lower[i], diag[i], upper[i]) acting on (x[i-1], x[i], x[i+1]);
/// lower[0] and upper[n-1] are ignored. The factorisation is Thomas' algorithm (LU without pivoting),
/// which is stable for the matrices used here (diagonally dominant or weakly dominant and irreducible,
/// as the implicit stage matrices of the plant are). A zero or non-finite pivot is reported by `factor`.

#include <Eigen/Core>

namespace tentacle {

class Tridiagonal {
 public:
  Tridiagonal() = default;
  /// Factors the matrix; returns false (and leaves the object unusable) on a zero or non-finite pivot.
  /// Throws std::invalid_argument when the three vectors differ in size.
  bool factor(const Eigen::VectorXd& lower, const Eigen::VectorXd& diag, const Eigen::VectorXd& upper);
  /// Solves A x = rhs in place (x holds rhs on entry). Size must be size(); no allocation.
  void solve_in_place(Eigen::Ref<Eigen::VectorXd> x) const;
  /// y = A x (the unfactored matrix), for residual checks. No allocation.
  void multiply(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y) const;
  [[nodiscard]] int size() const { return static_cast<int>(diag_.size()); }
  [[nodiscard]] bool ok() const { return ok_; }

 private:
  Eigen::VectorXd lower_, diag_, upper_;  // the matrix as given
  Eigen::VectorXd cprime_, inv_pivot_;    // Thomas factors
  bool ok_ = false;
};

}  // namespace tentacle
