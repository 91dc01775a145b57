#include "tentacle/control/phase_controller.hpp"

#include <algorithm>
#include <stdexcept>

namespace tentacle {

double TorqueLimits::apply(double tau, double prev) const noexcept {
  if (torque_rate_limit > 0) {
    const double dmax = torque_rate_limit * period;
    tau = std::clamp(tau, prev - dmax, prev + dmax);
  }
  if (torque_limit > 0) tau = std::clamp(tau, -torque_limit, torque_limit);
  return tau;
}

namespace {
TorqueLimits limits_of(const ControllerSpec& c, double period) {
  TorqueLimits l;
  l.torque_limit = c.torque_limit;
  l.torque_rate_limit = c.torque_rate_limit;
  l.period = period;
  return l;
}
}  // namespace

bool PhaseController::design(const ControllerSpec& c, const DistributedModel& model, int layout,
                             const AngleNetworkModel& network, const std::array<Eigen::VectorXd, 2>& w_now,
                             const Eigen::VectorXd* reading, double period) {
  if (c.kind == ControllerKind::kExternal)
    throw std::invalid_argument("PhaseController::design: expected a designed kind (theorem1, theorem2 or none), "
                                "got external (use attach)");
  kind_ = c.kind;
  owned_.reset();
  law_ = nullptr;
  limits_ = limits_of(c, period);
  ok_ = true;
  message_.clear();
  if (c.kind == ControllerKind::kTheorem1) {
    t1_ = design_theorem1(model, layout, network, c, w_now);
    if (!t1_.ok) {
      ok_ = false;
      message_ = t1_.message;
      return false;
    }
    owned_ = std::make_unique<Theorem1Controller>(t1_.gains);
  } else if (c.kind == ControllerKind::kTheorem2) {
    t2_ = design_theorem2(model, layout, c, w_now, reading);
    if (!t2_.ok) {
      ok_ = false;
      message_ = t2_.message;
      return false;
    }
    owned_ = std::make_unique<Theorem2Controller>(t2_.gains);
  }
  law_ = owned_.get();
  return true;
}

PhaseController::PhaseController(const PhaseController& o)
    : kind_(o.kind_), t1_(o.t1_), t2_(o.t2_), law_(o.law_), limits_(o.limits_), prev_(o.prev_), t_last_(o.t_last_),
      ok_(o.ok_), message_(o.message_) {
  if (o.owned_) {
    if (kind_ == ControllerKind::kTheorem1) owned_ = std::make_unique<Theorem1Controller>(t1_.gains);
    if (kind_ == ControllerKind::kTheorem2) owned_ = std::make_unique<Theorem2Controller>(t2_.gains);
    law_ = owned_.get();
  }
}

PhaseController& PhaseController::operator=(const PhaseController& o) {
  if (this != &o) *this = PhaseController(o);
  return *this;
}

void PhaseController::rebind(Controller* law) {
  if (law == nullptr)
    throw std::invalid_argument("PhaseController::rebind: expected a Controller, got a null pointer");
  if (kind_ == ControllerKind::kExternal) law_ = law;
}

void PhaseController::attach(Controller* law, const ControllerSpec& c, double period) {
  if (law == nullptr)
    throw std::invalid_argument("PhaseController::attach: expected a Controller, got a null pointer");
  kind_ = ControllerKind::kExternal;
  owned_.reset();
  law_ = law;
  limits_ = limits_of(c, period);
  ok_ = true;
  message_.clear();
}

Channels PhaseController::command(const Readings& r, double t) noexcept {
  Channels tau{0.0, 0.0};
  if (law_ != nullptr) law_->compute(r, tau);
  for (int ch = 0; ch < 2; ++ch) {
    tau[ch] = limits_.apply(tau[ch], prev_[ch]);
    prev_[ch] = tau[ch];
  }
  t_last_ = t;
  return tau;
}

}  // namespace tentacle
