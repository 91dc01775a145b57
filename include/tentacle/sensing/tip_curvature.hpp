#pragma once
/// \file tip_curvature.hpp
/// The tip curvature sensor of Problem B (paper Fig. 4b, spec §4.2):
///   kappa_m = (omega(l) - omega(l - L_s)) / L_s, rad/m, and its rate (omega_t in place of omega),
/// with the sensing length L_s (default one vertebra, l/24: the film sits on the upper element).
/// In the continuum PDE kappa(t, l) = tau / EI at every instant (BC (3.3) = (3.46)); the finite L_s is what
/// gives the measurement its dynamics.

#include <Eigen/Core>

#include "tentacle/sensing/backbone_basis.hpp"

namespace tentacle {

struct TipCurvatureModel {
  double length = 0.0;      ///< L_s, m
  Eigen::VectorXd P;        ///< kappa_m = P . samples
};

/// Compiles the sensor for the arm end `l` and sensing length L_s (> 0, <= l).
TipCurvatureModel compile_tip_curvature(double L_s, const BackboneBasis& basis, double l);

}  // namespace tentacle
