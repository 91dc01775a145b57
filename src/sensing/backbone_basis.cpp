#include "tentacle/sensing/backbone_basis.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>

namespace tentacle {

namespace {

// 8-point Gauss-Legendre nodes and weights on [-1, 1]
constexpr std::array<double, 8> kGx{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                    -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                    0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGw{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                    0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                    0.2223810344533745, 0.1012285362903763};

// integrates g over [a, b] cut at every break inside it
template <class G>
void integrate_pieces(double a, double b, const std::vector<double>& breaks, G&& g) {
  std::vector<double> cuts{a};
  for (double x : breaks)
    if (x > a && x < b) cuts.push_back(x);
  cuts.push_back(b);
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double lo = cuts[k], hi = cuts[k + 1], half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    if (half <= 0) continue;
    for (int j = 0; j < 8; ++j) g(mid + half * kGx[j], half * kGw[j]);
  }
}

}  // namespace

Eigen::VectorXd integral_weights(const BackboneBasis& basis, const std::function<double(double)>& f, double a,
                                 double b, const std::vector<double>& breaks) {
  const int n = basis.size();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  if (b <= a) return c;
  if (basis.kind == BackboneBasis::Kind::kNodes) {
    const auto& s = basis.s;
    for (int i = 0; i + 1 < n; ++i) {
      const double lo = std::max(a, s(i)), hi = std::min(b, s(i + 1));
      if (hi <= lo) continue;
      const double h = s(i + 1) - s(i);
      integrate_pieces(lo, hi, breaks, [&](double x, double wq) {
        const double fx = f(x) * wq, t = (x - s(i)) / h;
        c(i) += fx * (1.0 - t);
        c(i + 1) += fx * t;
      });
    }
  } else {
    for (int i = 0; i < n; ++i) {
      const double lo = std::max(a, basis.start(i)), hi = std::min(b, basis.end(i));
      if (hi <= lo) continue;
      integrate_pieces(lo, hi, breaks, [&](double x, double wq) { c(i) += f(x) * wq; });
    }
  }
  return c;
}

Eigen::VectorXd point_weights(const BackboneBasis& basis, double s) {
  const int n = basis.size();
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  if (n == 0) throw std::invalid_argument("point_weights: empty basis");
  if (basis.kind == BackboneBasis::Kind::kNodes) {
    const auto& x = basis.s;
    if (n == 1) {
      c(0) = 1.0;
      return c;
    }
    const auto it = std::upper_bound(x.data(), x.data() + n, s);
    const int j = std::clamp(static_cast<int>(it - x.data()), 1, n - 1);
    const double t = (s - x(j - 1)) / (x(j) - x(j - 1));
    c(j - 1) = 1.0 - t;
    c(j) = t;
  } else {
    int j = n - 1;
    // a point within round-off of a span end belongs to that (proximal) span
    for (int i = 0; i < n; ++i)
      if (s <= basis.end(i) + 1e-9 * (basis.end(i) - basis.start(i))) {
        j = i;
        break;
      }
    c(j) = 1.0;
  }
  return c;
}

}  // namespace tentacle
