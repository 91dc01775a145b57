#pragma once
/// \file angle_network.hpp
/// The angle-sensor network of Problem A and its xi-weighted state vector (paper (3.6)-(3.14), spec §4.1).
///
/// Sensor i at xi_i has the spatial weight (3.11), simplified to one cosine half-wave of width w = rho/j:
///   chi^i(s) = cos(pi (s - xi_i) / w) for |s - xi_i| <= w/2 and s in the sensing domain [s_a, s_b], else 0,
/// where [s_a, s_b] is the phase's free interval (sensing/sensing_domain.hpp: s_b = l, or the start of a locked
/// distal run, where the tip couple acts; spec §3.3, §4.1),
/// an eigenfunction of d^2/ds^2 with Lambda = pi^2 / w^2 (3.12) (Section 5: w = 0.12012 m, Lambda = 684).
/// The amplitude A cancels in every formula and is 1 here.
///
/// Readings (one per sensor and channel): y_i = int chi^i omega ds (integral reading, default) or
/// y_i = omega(xi_i) int chi^i ds (point reading), and their rates (omega_t in place of omega).
/// WSV (3.8): omega~ = (1/chi_bar) sum_i y_i, chi_bar = sum_i int chi^i ds (3.10), summed over every sensor
/// whose weight meets the domain (erratum E5: the sum includes xi_0). Gain G = chi_bar / chi(s_b) of (4.2).
/// Per-sensor estimate omega^_i = y_i / int chi^i ~ omega(xi_i); chord curvature
/// kappa^ = (omega^_last - omega^_first) / (xi_last - xi_first) (spec §4.1).

#include <Eigen/Core>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sensing/backbone_basis.hpp"

namespace tentacle {

/// chi^i(s) of (3.11) with A = 1 (no domain truncation).
double sensor_weight(double s, double xi, double width);

/// The network compiled for one sensing domain [s_a, l] and one plant basis.
struct AngleNetworkModel {
  int n_sensors = 0;
  std::vector<double> positions;     ///< xi_i, m
  double width = 0.0;                ///< w, m
  double Lambda = 0.0;               ///< pi^2 / w^2, 1/m^2
  double domain_begin = 0.0;         ///< s_a, m
  double domain_end = 0.0;           ///< s_b, m (l unless a distal run is locked)
  std::vector<Eigen::VectorXd> W;    ///< y_i = W[i] . samples (basis size each)
  std::vector<double> chi_int;       ///< int chi^i ds over the domain, m (0: sensor outside the domain)
  double chi_bar = 0.0;              ///< (3.10), m
  double chi_tip = 0.0;              ///< chi(s_b) = sum_i chi^i(s_b)
  double G = 0.0;                    ///< chi_bar / chi(s_b), m (inf when chi(s_b) = 0)
  Eigen::VectorXd wsv;               ///< omega~ = wsv . samples (the WSV functional)
};

/// Compiles the network on [s_a, s_b] (the last argument: s_b, the end of the sensing domain, where chi and G
/// are evaluated). Throws std::invalid_argument when the spec is malformed.
AngleNetworkModel compile_angle_network(const AngleNetworkSpec& spec, const BackboneBasis& basis, double s_a,
                                        double l);

}  // namespace tentacle
