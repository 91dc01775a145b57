#pragma once
/// \file warnings.hpp
/// Runtime warnings, counted like MuJoCo's mjData::warning: conditions under which a run goes on but its
/// results deserve a second look. Each kind keeps {count, first time, worst value} in `Data::warnings`.
///
/// `check_warnings(model, data)` updates them from the state after a step; the run loop (sim/run.hpp) calls it
/// after every step and once at t = 0, and a user stepping by hand can call it the same way. It is noexcept and
/// does not allocate. `count` counts the steps (states) at which the condition held, except
/// kSampledLoopUnstable, which counts phases. `first_time` is the time of the first such state (s),
/// `worst` the largest value of the kind's measure (below). Messages (`warning_message`) are built off the loop.
///
/// Kinds and their measure (`worst`):
///  - kSampledLoopUnstable: a sampled phase whose discrete closed loop (the zero-order-hold map of the design
///    model at the controller's rate) has spectral radius > 1: the loop the paper proves stable in continuous
///    time is unstable as sampled. Measure: the spectral radius. Counted once per phase, at its start.
///  - kFilmSaturation: the ADC of a thick-film sensor that feeds the law (chain, Theorem 2 with
///    controller.film_segment = k) clipped (plant/chain/thick_film.hpp). Measure: |true curvature| of its span, rad/m.
///  - kCurrentSaturation: the chain's motor current command exceeds motor.current_limit (the driver clips it;
///    plant/chain/chain_spec.hpp, kTendonMotor). Measure: |commanded current| before the clip, A.
///  - kFaceContact: joints of the chain bent beyond the contact angle, where the real vertebra faces touch
///    (contact is not modelled). Measure: the number of joints in contact.
///  - kUnderResolved: the angle between neighbouring node (or vertebra) tangents exceeds 0.5 rad somewhere: the
///    grid no longer resolves the arm. Measure: the largest such angle, rad.
///  - kTorqueSaturation: a sampled controller's command sits at controller.torque_limit. Measure: |tau|, N m.
///  - kSingularPosition: some sample at the chart singularity sin q = 0 (3-D; theta undefined there, the
///    "singular position" of Theorems 1 and 2). Measure: 1.
///  - kContactNotConverged: the chain's contact solve (world.objects, docs/contact.md) stopped at
///    world.contact.max_iterations sweeps in an accepted substep. Measure: such substeps in one step.

#include <array>
#include <string>

namespace tentacle {

struct Model;
struct Data;

enum class WarningKind {
  kSampledLoopUnstable,
  kFilmSaturation,
  kCurrentSaturation,
  kFaceContact,
  kUnderResolved,
  kTorqueSaturation,
  kSingularPosition,
  kContactNotConverged,
};
inline constexpr int kWarningKinds = 8;

/// snake_case name of the kind, as in summary.json ("sampled_loop_unstable", ...).
const char* to_string(WarningKind k);

struct WarningStat {
  long long count = 0;     ///< states (steps) at which the condition held; phases for kSampledLoopUnstable
  double first_time = 0.0; ///< s, valid when count > 0
  double worst = 0.0;      ///< the kind's measure, its largest value (see above)
};

struct Warnings {
  std::array<WarningStat, kWarningKinds> stat{};
  int phases_checked = 0;  ///< designs already looked at by kSampledLoopUnstable
  [[nodiscard]] const WarningStat& operator[](WarningKind k) const { return stat[static_cast<int>(k)]; }
  WarningStat& operator[](WarningKind k) { return stat[static_cast<int>(k)]; }
  [[nodiscard]] bool any() const {
    for (const auto& s : stat)
      if (s.count > 0) return true;
    return false;
  }
  /// Records one occurrence at time t with measure `value`.
  void note(WarningKind k, double t, double value) noexcept {
    WarningStat& s = (*this)[k];
    if (s.count++ == 0) {
      s.first_time = t;
      s.worst = value;
    } else if (value > s.worst) {
      s.worst = value;
    }
  }
};

/// The largest node-to-node tangent angle above which a shape counts as under-resolved, rad.
inline constexpr double kUnderResolvedAngle = 0.5;

/// Updates `d.warnings` from the current state of `d` (see above). noexcept, no allocation.
void check_warnings(const Model& m, Data& d) noexcept;

/// One sentence for a kind that occurred, e.g. "torque saturation: the command sat at controller.torque_limit
/// = 0.5 N m in 120 steps, first at t = 0.001 s".
std::string warning_message(WarningKind k, const WarningStat& s);

}  // namespace tentacle
