#include "tentacle/control/theorem1_controller.hpp"

namespace tentacle {

Theorem1Controller::Theorem1Controller(Theorem1Gains g) : g_(std::move(g)) {}

void Theorem1Controller::compute(const Readings& r, Channels& tau) {
  for (int ch = 0; ch < 2; ++ch) {
    if (ch >= g_.n_channels) {
      tau[ch] = 0.0;
      continue;
    }
    // omega~ and its rate from the readings of the sensors in use, (3.8)
    double sum = 0.0, sum_rate = 0.0;
    for (std::size_t i = 0; i < g_.used.size(); ++i)
      if (g_.used[i]) {
        sum += r.y[ch](static_cast<Eigen::Index>(i));
        sum_rate += r.y_rate[ch](static_cast<Eigen::Index>(i));
      }
    const double wsv = sum / g_.chi_bar, wsv_rate = sum_rate / g_.chi_bar;
    tau[ch] = g_.tau_d[ch] + g_.G * (g_.k1[ch] * (g_.wsv_d[ch] - wsv) - g_.k2[ch] * wsv_rate);
  }
}

bool Theorem1Controller::linear_law(LinearLaw& law) const {
  const auto n = static_cast<Eigen::Index>(g_.used.size());
  for (int ch = 0; ch < 2; ++ch) {
    law.dy[ch] = Eigen::VectorXd::Zero(n);
    law.dy_rate[ch] = Eigen::VectorXd::Zero(n);
    law.dkappa[ch] = law.dkappa_rate[ch] = 0.0;
    law.offset[ch] = 0.0;
    if (ch >= g_.n_channels) continue;
    law.offset[ch] = g_.tau_d[ch] + g_.G * g_.k1[ch] * g_.wsv_d[ch];
    for (Eigen::Index i = 0; i < n; ++i)
      if (g_.used[static_cast<std::size_t>(i)]) {
        law.dy[ch](i) = -g_.G * g_.k1[ch] / g_.chi_bar;
        law.dy_rate[ch](i) = -g_.G * g_.k2[ch] / g_.chi_bar;
      }
  }
  return true;
}

}  // namespace tentacle
