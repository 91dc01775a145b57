#pragma once
/// \file phase_controller.hpp
/// The controller of one phase, as the offline simulation and a real-time rig loop both run it:
///
///   PhaseController pc;
///   if (!pc.design(spec.controller, design_model, layout, network, w_now, &reading, period))   // off the loop:
///     report(pc.message());                                                                     // allocates
///   pc.reset(last_applied_torque);
///   for (;;) { Readings r = read_sensors(); Channels tau = pc.command(r, t); apply(tau); }       // in the loop
///
/// `design` computes tau_d, G and the weights of the phase's law from the design model (controller_design.hpp:
/// Theorem 1 (4.2) or Theorem 2 (4.5)) and may fail with a message; `attach` uses a caller's Controller instead
/// (ControllerKind::kExternal). `command` is noexcept and allocation-free: the law on the readings, then the
/// phase's limits (TorqueLimits, in this order: rate limit against the previous command, then saturation).
/// Every command goes through the limits, the first one of a phase included.
///
/// `FilmRateEstimator` is the thick-film sensors' rate estimate (a filtered backward difference of successive
/// delivered readings, sensors.film.rate_filter) that the Theorem 2 film law reads as Readings::film_kappa_rate;
/// a rig loop that reads its films calls it at each film sample instant, as the simulation's sensing does.
///
/// Core only (Eigen); no YAML, no I/O.

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "tentacle/control/controller.hpp"
#include "tentacle/control/controller_design.hpp"
#include "tentacle/plant/distributed_plant.hpp"
#include "tentacle/scenario/scenario_spec.hpp"
#include "tentacle/sensing/angle_network.hpp"

namespace tentacle {

/// The limits every command of a phase goes through (ControllerSpec::torque_limit, torque_rate_limit).
struct TorqueLimits {
  double torque_limit = 0.0;       ///< |tau| <= torque_limit, N m; 0 = none
  double torque_rate_limit = 0.0;  ///< |tau_k - tau_{k-1}| <= torque_rate_limit * period, N m/s; 0 = none
  double period = 0.0;             ///< control period (time between commands), s
  /// tau limited against the previous command `prev`: rate limit first, then saturation.
  [[nodiscard]] double apply(double tau, double prev) const noexcept;
};

class PhaseController {
 public:
  PhaseController() = default;
  /// A copy runs on its own: a designed law is re-created from the copied design (the laws are stateless), an
  /// attached (external) law is shared (the caller's object: rebind() gives the copy another one).
  PhaseController(const PhaseController& o);
  PhaseController& operator=(const PhaseController& o);
  PhaseController(PhaseController&&) noexcept = default;
  PhaseController& operator=(PhaseController&&) noexcept = default;
  ~PhaseController() = default;
  /// Designs the phase's law from the design model (allocating; off the loop). `c.kind` kTheorem1 uses
  /// `network` (weights over the design model's nodes); kTheorem2 uses `reading` (its sensor as a functional of
  /// the design model's nodes, or null); kNone designs nothing (ok). w_now: the design model's state at the
  /// phase start (n_nodes per channel). period: control period, s (the rate limit's time step). Returns ok();
  /// on failure message() says why. Throws std::invalid_argument for kExternal (use attach).
  bool design(const ControllerSpec& c, const DistributedModel& model, int layout, const AngleNetworkModel& network,
              const std::array<Eigen::VectorXd, 2>& w_now, const Eigen::VectorXd* reading, double period);
  /// Uses the caller's controller (not owned; must outlive the phase) with the limits of `c`. Throws
  /// std::invalid_argument when law is null.
  void attach(Controller* law, const ControllerSpec& c, double period);
  /// Replaces an attached law by `law` (a copy of the data with its own copy of the caller's controller), keeping
  /// the limits and the last command. No effect unless kind() is kExternal. Throws std::invalid_argument when law
  /// is null.
  void rebind(Controller* law);

  /// One command at time t (s): the law on the readings, then the limits; the result is also last().
  /// noexcept, no allocation (the law's compute must not allocate). No law: zero torque.
  Channels command(const Readings& r, double t) noexcept;
  /// Sets the previous command the rate limit starts from (the torque applied before this phase's first command).
  void reset(const Channels& previous) noexcept { prev_ = previous; }

  [[nodiscard]] bool ok() const { return ok_; }
  [[nodiscard]] const std::string& message() const { return message_; }
  [[nodiscard]] ControllerKind kind() const { return kind_; }
  [[nodiscard]] Controller* law() const { return law_; }  ///< the law in use (owned or attached), or null
  [[nodiscard]] const TorqueLimits& limits() const { return limits_; }
  [[nodiscard]] const Channels& last() const { return prev_; }  ///< last command (after limits), N m
  [[nodiscard]] double last_time() const { return t_last_; }    ///< time of the last command, s
  [[nodiscard]] const Theorem1Design& theorem1() const { return t1_; }
  [[nodiscard]] const Theorem2Design& theorem2() const { return t2_; }

 private:
  ControllerKind kind_ = ControllerKind::kNone;
  Theorem1Design t1_;
  Theorem2Design t2_;
  std::unique_ptr<Controller> owned_;
  Controller* law_ = nullptr;  // owned_.get() or the attached controller (heap or caller: stable across moves)
  TorqueLimits limits_;
  Channels prev_{0.0, 0.0};
  double t_last_ = 0.0;
  bool ok_ = true;
  std::string message_;
};

/// Rate estimate of sampled thick-film readings: at each new sample k (period T),
///   raw_k = (kappa_k - kappa_{k-1}) / T (0 at the first sample),  rate_k = rate_{k-1} + a (raw_k - rate_{k-1}),
/// a = T / (filter + T): a first-order low-pass with time constant `filter` (s; 0 = the raw difference).
class FilmRateEstimator {
 public:
  void configure(double period, double filter) noexcept {
    period_ = period;
    filter_ = filter;
    a_ = period / (filter + period);
    primed_ = false;
  }
  /// Forgets the previous sample (the next update gives raw = 0).
  void reset() noexcept { primed_ = false; }
  /// One new sample of n films: `now` the delivered readings; kappa (the previous delivered readings on entry)
  /// and rate are updated in place. No allocation.
  void update(int n, const double* now, double* kappa, double* rate) noexcept {
    for (int f = 0; f < n; ++f) {
      const double raw = primed_ ? (now[f] - kappa[f]) / period_ : 0.0;
      rate[f] += a_ * (raw - rate[f]);
      kappa[f] = now[f];
    }
    primed_ = true;
  }
  /// The same after a gap: the new sample comes `interval` s after the previous one (a rig frame lost), so the
  /// difference is divided by it and the filter advances by it (a = interval / (filter + interval)).
  void update(int n, const double* now, double* kappa, double* rate, double interval) noexcept {
    const double a = interval / (filter() + interval);
    for (int f = 0; f < n; ++f) {
      const double raw = primed_ ? (now[f] - kappa[f]) / interval : 0.0;
      rate[f] += a * (raw - rate[f]);
      kappa[f] = now[f];
    }
    primed_ = true;
  }
  /// The filter's time constant, s.
  [[nodiscard]] double filter() const noexcept { return filter_; }

 private:
  double period_ = 1.0, a_ = 1.0, filter_ = 0.0;
  bool primed_ = false;
};

}  // namespace tentacle
