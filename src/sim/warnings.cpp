#include "tentacle/sim/warnings.hpp"

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/kinematics/backbone.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle {

namespace {

// the angle between neighbouring sample tangents where it exceeds kUnderResolvedAngle somewhere: the largest one
// (rad); otherwise some value <= kUnderResolvedAngle. A vectorised pass first (no libm), the exact angles only
// when that pass finds a step above the threshold.
double largest_tangent_step(const Model& m, const Data& d) {
  const Eigen::VectorXd& th = sample_angles(m, d, 0);
  const Eigen::Index n = th.size();
  if (n < 2) return 0.0;
  const auto dth = (th.tail(n - 1) - th.head(n - 1)).cwiseAbs();
  if (m.plant.n_channels == 1) {
    const double raw = dth.maxCoeff();
    if (!(raw > kUnderResolvedAngle)) return raw;
    double worst = 0.0;  // planar: the angle between the tangents is |Delta theta| folded into [0, pi]
    for (Eigen::Index i = 1; i < n; ++i) {
      double a = std::fmod(std::abs(th(i) - th(i - 1)), 2.0 * std::numbers::pi);
      if (a > std::numbers::pi) a = 2.0 * std::numbers::pi - a;
      worst = std::max(worst, a);
    }
    return worst;
  }
  const Eigen::VectorXd& q = sample_angles(m, d, 1);
  // the tangent map is 1-Lipschitz in each angle (|dt/dq| = 1, |dt/dtheta| = |sin q|), so the angle between the
  // tangents is at most |Delta theta| + |Delta q|
  const double bound = (dth + (q.tail(n - 1) - q.head(n - 1)).cwiseAbs()).maxCoeff();
  if (!(bound > kUnderResolvedAngle)) return bound;
  double worst = 0.0;
  for (Eigen::Index i = 1; i < n; ++i) {
    if (std::abs(th(i) - th(i - 1)) + std::abs(q(i) - q(i - 1)) <= std::max(worst, kUnderResolvedAngle)) continue;
    const double c = kinematics::tangent(th(i), q(i)).dot(kinematics::tangent(th(i - 1), q(i - 1)));
    worst = std::max(worst, std::acos(std::clamp(c, -1.0, 1.0)));
  }
  return worst;
}

}  // namespace

const char* to_string(WarningKind k) {
  switch (k) {
    case WarningKind::kSampledLoopUnstable: return "sampled_loop_unstable";
    case WarningKind::kFilmSaturation: return "film_adc_saturation";
    case WarningKind::kCurrentSaturation: return "motor_current_saturation";
    case WarningKind::kFaceContact: return "vertebra_face_contact";
    case WarningKind::kUnderResolved: return "under_resolved_shape";
    case WarningKind::kTorqueSaturation: return "torque_saturation";
    case WarningKind::kSingularPosition: return "singular_position";
    case WarningKind::kContactNotConverged: return "contact_not_converged";
  }
  return "unknown";
}

void check_warnings(const Model& m, Data& d) noexcept {
  Warnings& w = d.warnings;
  const double t = d.t;
  if (m.phases.empty() || d.phase < 0) return;
  const PhaseModel& ph = m.phases[static_cast<std::size_t>(d.phase)];
  const ControllerSpec& c = ph.spec.controller;
  const bool controlled = d.control.law() != nullptr;
  const bool sampled = controlled && !d.continuous;

  // sampled loop unstable: once per phase begun
  while (w.phases_checked < static_cast<int>(d.designs.size())) {
    const std::size_t p = static_cast<std::size_t>(w.phases_checked++);
    const double rho = d.designs[p].zoh_spectral_radius;  // NaN where not computed (continuous, external)
    const bool phase_sampled = m.phases[p].spec.controller.timing != ControlTiming::kContinuous;
    if (phase_sampled && d.designs[p].kind != ControllerKind::kNone && rho > 1.0)
      w.note(WarningKind::kSampledLoopUnstable, m.phases[p].t_start, rho);
  }

  if (m.is_chain) {
    // ADC saturation of the film sensor the law reads
    if (controlled && c.kind == ControllerKind::kTheorem2 && c.film_segment > 0 &&
        c.film_segment <= static_cast<int>(d.chain.films.size())) {
      const auto& film = d.chain.films[static_cast<std::size_t>(c.film_segment - 1)];
      if (film.saturated) w.note(WarningKind::kFilmSaturation, t, std::abs(film.curvature));
    }
    // motor current command beyond the driver's limit (the command of plant/chain/tendon.cpp before its clip)
    const ChainSpec& cs = m.chain.spec;
    if (cs.actuator == ChainActuator::kTendonMotor) {
      double worst = 0.0;
      for (int ch = 0; ch < m.plant.n_channels; ++ch) {
        const double i = d.chain_input.torque[static_cast<std::size_t>(ch)] / cs.tendon.cable_radius *
                         cs.motor.pulley_radius / (cs.motor.gear_ratio * cs.motor.torque_constant);
        worst = std::max(worst, std::abs(i));
      }
      if (worst > cs.motor.current_limit) w.note(WarningKind::kCurrentSaturation, t, worst);
    }
    if (d.chain.stats.face_contact > 0)
      w.note(WarningKind::kFaceContact, t, static_cast<double>(d.chain.stats.face_contact));
    if (d.chain.stats.contact_unconverged > 0)
      w.note(WarningKind::kContactNotConverged, t, static_cast<double>(d.chain.stats.contact_unconverged));
  }

  const double step_angle = largest_tangent_step(m, d);
  if (step_angle > kUnderResolvedAngle) w.note(WarningKind::kUnderResolved, t, step_angle);

  if (sampled && c.torque_limit > 0.0) {
    double worst = 0.0;
    for (int ch = 0; ch < m.plant.n_channels; ++ch) worst = std::max(worst, std::abs(d.tau_cmd[ch]));
    if (worst >= c.torque_limit) w.note(WarningKind::kTorqueSaturation, t, worst);
  }

  if (m.plant.n_channels > 1) {
    bool singular = m.is_chain && d.chain.stats.singular;
    const Eigen::VectorXd& q = sample_angles(m, d, 1);
    for (Eigen::Index i = 0; i < q.size() && !singular; ++i) singular = kinematics::chart_singular(q(i));
    if (singular) w.note(WarningKind::kSingularPosition, t, 1.0);
  }
}

namespace {
// a number for a person (six significant digits): t = 0.2719 s, not the step count's rounding 0.27190000000000003;
// the exact values are summary.json's first_time and worst
std::string readable(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}
}  // namespace

std::string warning_message(WarningKind k, const WarningStat& s) {
  const std::string n = std::to_string(s.count), t0 = readable(s.first_time), v = readable(s.worst);
  const std::string when = " in " + n + " step" + (s.count == 1 ? "" : "s") + ", first at t = " + t0 + " s";
  switch (k) {
    case WarningKind::kSampledLoopUnstable:
      return "sampled loop unstable: the zero-order-hold closed loop of " + n + " phase" + (s.count == 1 ? "" : "s") +
             " has spectral radius " + v + " > 1 (first phase starting at t = " + t0 +
             " s): raise controller.rate_hz or lower the gains";
    case WarningKind::kFilmSaturation:
      return "film ADC saturation: the thick-film sensor the law reads clipped" + when +
             " (true curvature up to " + v + " rad/m)";
    case WarningKind::kCurrentSaturation:
      return "motor current saturation: the current command exceeded motor.current_limit" + when + " (up to " + v +
             " A)";
    case WarningKind::kFaceContact:
      return "vertebra face contact: joints bent beyond the contact angle (faces touch; contact is not modelled)" +
             when + " (up to " + v + " joints)";
    case WarningKind::kUnderResolved:
      return "under-resolved shape: neighbouring tangents more than 0.5 rad apart" + when + " (up to " + v +
             " rad): refine the grid (plant.nodes; on the chain plant.vertebrae)";
    case WarningKind::kTorqueSaturation:
      return "torque saturation: the command sat at controller.torque_limit" + when + " (|tau| = " + v + " N m)";
    case WarningKind::kSingularPosition:
      return "singular position: the arm reached the chart singularity sin q = 0 (theta undefined)" + when;
    case WarningKind::kContactNotConverged:
      return "contact solve not converged: projected Gauss-Seidel stopped at world.contact.max_iterations" + when +
             " (up to " + v + " substeps in a step): raise world.contact.max_iterations or world.contact.tolerance";
  }
  return "unknown warning";
}

}  // namespace tentacle
