#include "tentacle/control/theorem2_controller.hpp"

namespace tentacle {

void Theorem2Controller::compute(const Readings& r, Channels& tau) {
  if (g_.source > 0) {  // a thick-film sensor: theta channel
    const auto k = static_cast<std::size_t>(g_.source - 1);
    tau[0] = g_.tau_d[0] + g_.K1[0] * (g_.kappa_d[0] - r.film_kappa[k]) - g_.K2[0] * r.film_kappa_rate[k];
    tau[1] = 0.0;
    return;
  }
  for (int ch = 0; ch < 2; ++ch)
    tau[ch] = ch < g_.n_channels
                  ? g_.tau_d[ch] + g_.K1[ch] * (g_.kappa_d[ch] - r.kappa_m[ch]) - g_.K2[ch] * r.kappa_m_rate[ch]
                  : 0.0;
}

bool Theorem2Controller::linear_law(LinearLaw& law) const {
  if (g_.source > 0) return false;  // the film rate is a filtered difference, not a linear reading
  for (int ch = 0; ch < 2; ++ch) {
    law.dy[ch].resize(0);
    law.dy_rate[ch].resize(0);
    const bool on = ch < g_.n_channels;
    law.offset[ch] = on ? g_.tau_d[ch] + g_.K1[ch] * g_.kappa_d[ch] : 0.0;
    law.dkappa[ch] = on ? -g_.K1[ch] : 0.0;
    law.dkappa_rate[ch] = on ? -g_.K2[ch] : 0.0;
  }
  return true;
}

}  // namespace tentacle
