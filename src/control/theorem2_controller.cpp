#include "tentacle/control/theorem2_controller.hpp"

namespace tentacle {

void Theorem2Controller::compute(const Readings& r, Channels& tau) {
  for (int ch = 0; ch < 2; ++ch)
    tau[ch] = ch < g_.n_channels
                  ? g_.tau_d[ch] + g_.K1[ch] * (g_.kappa_d[ch] - r.kappa_m[ch]) - g_.K2[ch] * r.kappa_m_rate[ch]
                  : 0.0;
}

bool Theorem2Controller::linear_law(LinearLaw& law) const {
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
