#pragma once
/// \file controller.hpp
/// One controller interface for every plant: sensor readings in, boundary torque out.
///
/// The distributed plant, the vertebra-chain plant and a real-time loop on a rig all call `compute`
/// with a `Readings` and apply the torque; a controller never sees the plant state. A controller whose law
/// is linear in the readings also reports it as a `LinearLaw`, which lets the distributed plant evaluate
/// the paper's ideal continuous-time controller implicitly (ControlTiming::kContinuous).
///
/// A controller that fails is a run status, not an exception: `compute` must not throw (the loop is noexcept);
/// a controller that cannot compute (a Python law that raised, a solver that did not converge) writes NaN into
/// `tau` and/or reports why through `failure()`. The simulation checks both after every sampled command and ends
/// the run with RunStatus::kControllerFailed (sim/simulation.hpp), nothing applied.

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "tentacle/sensing/readings.hpp"

namespace tentacle {

/// tau_ch = offset_ch + dy_ch . y_ch + dy_rate_ch . y_rate_ch + dkappa_ch kappa_m_ch + dkappa_rate_ch kappa_m_rate_ch
struct LinearLaw {
  Channels offset{0.0, 0.0};
  std::array<Eigen::VectorXd, 2> dy, dy_rate;  ///< (n_sensors) per channel, or empty
  Channels dkappa{0.0, 0.0}, dkappa_rate{0.0, 0.0};
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// The torque command (N m, per channel) for these readings. Must not allocate.
  virtual void compute(const Readings& r, Channels& tau) = 0;
  /// Fills `law` and returns true when the law is linear in the readings.
  virtual bool linear_law(LinearLaw& law) const = 0;
  [[nodiscard]] virtual std::string_view name() const = 0;
  /// Why the last compute() failed; empty when it did not. Read after every sampled command (must not allocate);
  /// the view must stay valid until the next compute(). Default: never fails.
  [[nodiscard]] virtual std::string_view failure() const { return {}; }
};

}  // namespace tentacle
