#include "tentacle/sensing/angle_network.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace tentacle {

double sensor_weight(double s, double xi, double width) {
  const double x = s - xi;
  if (std::abs(x) > 0.5 * width) return 0.0;
  return std::cos(std::numbers::pi * x / width);
}

AngleNetworkModel compile_angle_network(const AngleNetworkSpec& spec, const BackboneBasis& basis, double s_a,
                                        double l) {
  if (!(spec.width > 0)) throw std::invalid_argument("compile_angle_network: width must be > 0");
  AngleNetworkModel net;
  net.n_sensors = static_cast<int>(spec.positions.size());
  net.positions = spec.positions;
  net.width = spec.width;
  net.Lambda = std::numbers::pi * std::numbers::pi / (spec.width * spec.width);
  net.domain_begin = s_a;
  net.domain_end = l;
  net.wsv = Eigen::VectorXd::Zero(basis.size());
  for (double xi : spec.positions) {
    const double lo = std::max(s_a, xi - 0.5 * spec.width), hi = std::min(l, xi + 0.5 * spec.width);
    const auto chi = [xi, w = spec.width](double s) { return sensor_weight(s, xi, w); };
    // int chi ds, analytically: (w/pi) [sin(pi (s - xi)/w)] from lo to hi
    double integral = 0.0;
    if (hi > lo)
      integral = spec.width / std::numbers::pi *
                 (std::sin(std::numbers::pi * (hi - xi) / spec.width) - std::sin(std::numbers::pi * (lo - xi) / spec.width));
    Eigen::VectorXd Wi = Eigen::VectorXd::Zero(basis.size());
    if (hi > lo) {
      if (spec.reading == AngleNetworkSpec::Reading::kIntegral)
        Wi = integral_weights(basis, chi, lo, hi, {xi});
      else
        Wi = integral * point_weights(basis, xi);
    }
    net.W.push_back(Wi);
    net.chi_int.push_back(integral);
    net.chi_bar += integral;
    if (l >= lo && l <= hi) net.chi_tip += chi(l);
    net.wsv += Wi;
  }
  if (net.chi_bar > 0) net.wsv /= net.chi_bar;
  net.G = net.chi_tip != 0.0 ? net.chi_bar / net.chi_tip : std::numeric_limits<double>::infinity();
  return net;
}

}  // namespace tentacle
