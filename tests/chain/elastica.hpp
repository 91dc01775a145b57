#pragma once
// Independent reference: the planar inextensible elastica of a cantilever clamped horizontally,
// under a vertical tip load P and a uniform vertical load w per length (both downward), solved by
// shooting on phi'(0) with a fine RK4 (no library code):
//   EI phi''(s) = -(P + w (l - s)) cos phi(s),  phi(0) = 0,  phi'(l) = 0,
//   x' = cos phi, y' = -sin phi  (phi: the tangent's angle below the horizontal; y downward deflection).
// Checked against Bisshopp & Drucker's (1945) tabulated end-load values in chain_elastica_test.cpp.
#include <array>
#include <cmath>

namespace elastica {

struct Tip {
  double deflection = 0;  // downward tip displacement, m
  double shortening = 0;  // l - horizontal tip coordinate, m
  double angle = 0;       // tip slope below the horizontal, rad
};

struct Cantilever {
  double l = 1, EI = 1, P = 0, w = 0;

  // Integrates from s = 0 with phi'(0) = c; returns (phi, phi', x, y) at s = l.
  std::array<double, 4> shoot(double c, int steps = 20000) const {
    std::array<double, 4> y{0, c, 0, 0};
    const double h = l / steps;
    auto f = [&](double s, const std::array<double, 4>& u) {
      return std::array<double, 4>{u[1], -(P + w * (l - s)) * std::cos(u[0]) / EI, std::cos(u[0]), std::sin(u[0])};
    };
    for (int i = 0; i < steps; ++i) {
      const double s = i * h;
      std::array<double, 4> k1 = f(s, y), t, k2, k3, k4;
      for (int j = 0; j < 4; ++j) t[j] = y[j] + 0.5 * h * k1[j];
      k2 = f(s + 0.5 * h, t);
      for (int j = 0; j < 4; ++j) t[j] = y[j] + 0.5 * h * k2[j];
      k3 = f(s + 0.5 * h, t);
      for (int j = 0; j < 4; ++j) t[j] = y[j] + h * k3[j];
      k4 = f(s + h, t);
      for (int j = 0; j < 4; ++j) y[j] += h / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
    }
    return y;
  }

  // Bisection on the free-end condition phi'(l) = 0 over c in [0, (P l + w l^2 / 2) / EI] (the
  // linear clamp curvature bounds the nonlinear one: cos phi <= 1).
  Tip solve() const {
    double lo = 0, hi = (P * l + 0.5 * w * l * l) / EI * 1.0000001;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (shoot(mid, 2000)[1] > 0 ? hi : lo) = mid;  // phi'(l) grows with c
    }
    // Refine with the fine grid by secant from the coarse root.
    double c0 = 0.5 * (lo + hi), c1 = c0 * (1 + 1e-6);
    double f0 = shoot(c0)[1], f1 = shoot(c1)[1];
    for (int it = 0; it < 20 && std::abs(f1) > 1e-15 && f1 != f0; ++it) {
      const double c2 = c1 - f1 * (c1 - c0) / (f1 - f0);
      c0 = c1, f0 = f1, c1 = c2, f1 = shoot(c1)[1];
    }
    const auto y = shoot(c1);
    return {y[3], l - y[2], y[0]};
  }
};

}  // namespace elastica
