#pragma once
/// \file theorem1_controller.hpp
/// Law (4.2) of Theorem 1 as cleaned in spec §6.1 (Problem A, angle-sensor network):
///   tau = tau_d - Delta tau,  Delta tau = G (-K1 Delta omega~ - K2 Delta omega~_t),  G = chi_bar / chi(l),
/// i.e. tau = tau_d + G (K1 (omega~^d - omega~) - K2 omega~_t), a proper PD on the weighted state (3.8),
/// with omega~ = (1/chi_bar) sum_i y_i and omega~_t = (1/chi_bar) sum_i y_rate_i over the sensors in use.

#include <vector>

#include "tentacle/control/controller.hpp"

namespace tentacle {

struct Theorem1Gains {
  Channels k1{0.0, 0.0}, k2{0.0, 0.0};  ///< per channel: k1 in N/rad, k2 in N s/rad
  Channels tau_d{0.0, 0.0};             ///< desired torque, N m
  Channels wsv_d{0.0, 0.0};             ///< desired weighted state omega~^d, rad
  double G = 0.0;                       ///< chi_bar / chi(l), m
  double chi_bar = 0.0;                 ///< m
  std::vector<bool> used;               ///< which sensors enter the WSV (weight meets the domain)
  int n_channels = 1;
};

class Theorem1Controller final : public Controller {
 public:
  explicit Theorem1Controller(Theorem1Gains g);
  void compute(const Readings& r, Channels& tau) override;
  bool linear_law(LinearLaw& law) const override;
  [[nodiscard]] std::string_view name() const override { return "theorem1"; }
  [[nodiscard]] const Theorem1Gains& gains() const { return g_; }

 private:
  Theorem1Gains g_;
};

}  // namespace tentacle
