#pragma once
/// \file readings.hpp
/// What the sensors deliver to a controller: the only input a controller ever sees.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

struct Readings {
  double t = 0.0;                              ///< time of the reading, s
  std::array<Eigen::VectorXd, 2> y;            ///< angle network readings y_i per channel (n_sensors), rad m
  std::array<Eigen::VectorXd, 2> y_rate;       ///< their rates, rad m / s
  Channels kappa_m{0.0, 0.0};                  ///< tip curvature reading per channel, rad/m
  Channels kappa_m_rate{0.0, 0.0};             ///< its rate, rad/(m s)
  std::vector<double> film_kappa;              ///< thick-film sensors (chain), calibrated curvature per segment, rad/m
  std::vector<double> film_kappa_rate;         ///< their filtered backward-difference rates, rad/(m s)
};

}  // namespace tentacle
