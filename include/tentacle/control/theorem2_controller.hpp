#pragma once
/// \file theorem2_controller.hpp
/// Law (4.5) of Theorem 2 (Problem B, tip curvature sensor), spec §6.2:
///   Delta tau = -K1 (kappa_d(l) - kappa_m) + K2 kappa_m_t,  i.e.  tau = tau_d + K1 (kappa_d(l) - kappa_m) - K2 kappa_m_t.
/// tau_d = EI kappa_d(l) on the distributed plant (BC (3.46)), or the reduced model's (A3.1).

#include "tentacle/control/controller.hpp"

namespace tentacle {

struct Theorem2Gains {
  Channels K1{0.0, 0.0}, K2{0.0, 0.0};  ///< N m^2/rad, N m^2 s/rad
  Channels kappa_d{0.0, 0.0};           ///< desired tip curvature kappa_d(l), rad/m
  Channels tau_d{0.0, 0.0};             ///< N m
  int n_channels = 1;
  int source = 0;                       ///< 0: the tip curvature sensor; k >= 1: the thick-film sensor of segment k
                                        ///< (theta channel only; the film measures kappa_theta, paper Section 6)
};

class Theorem2Controller final : public Controller {
 public:
  explicit Theorem2Controller(Theorem2Gains g) : g_(g) {}
  void compute(const Readings& r, Channels& tau) override;
  bool linear_law(LinearLaw& law) const override;
  [[nodiscard]] std::string_view name() const override { return "theorem2"; }
  [[nodiscard]] const Theorem2Gains& gains() const { return g_; }

 private:
  Theorem2Gains g_;
};

}  // namespace tentacle
