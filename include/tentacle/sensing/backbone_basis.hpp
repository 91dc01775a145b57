#pragma once
/// \file backbone_basis.hpp
/// How a plant represents the angle field omega(s) for its sensors, so that every sensor is a fixed
/// linear functional of the plant's samples, computed once (never in the step loop).
///
/// kNodes: omega is piecewise linear between samples at the node positions `s` (distributed plant).
/// kSpans: omega is piecewise constant on spans [start_i, end_i] (vertebra chain: one rigid element each).

#include <Eigen/Core>
#include <functional>

namespace tentacle {

struct BackboneBasis {
  enum class Kind { kNodes, kSpans };
  Kind kind = Kind::kNodes;
  Eigen::VectorXd s;      ///< kNodes: node positions, increasing, m
  Eigen::VectorXd start;  ///< kSpans: span starts, m
  Eigen::VectorXd end;    ///< kSpans: span ends, m
  [[nodiscard]] int size() const { return static_cast<int>(kind == Kind::kNodes ? s.size() : start.size()); }
};

/// Weights c with int_a^b f(s) omega(s) ds = c . samples, exact for the basis' omega and accurate to
/// round-off for f smooth between the listed `breaks` (8-point Gauss-Legendre on every piece).
Eigen::VectorXd integral_weights(const BackboneBasis& basis, const std::function<double(double)>& f, double a,
                                 double b, const std::vector<double>& breaks);

/// Weights c with omega(s) = c . samples (interpolation for kNodes; the containing span for kSpans,
/// the proximal one at a span boundary).
Eigen::VectorXd point_weights(const BackboneBasis& basis, double s);

}  // namespace tentacle
