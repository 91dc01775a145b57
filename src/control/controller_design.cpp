#include "tentacle/control/controller_design.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/plant/distributed_statics.hpp"

namespace tentacle {

namespace {

constexpr double kRest = std::numbers::pi / 2.0;

double interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (xs.size() == 1) return ys[0];
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t j = std::clamp<std::size_t>(static_cast<std::size_t>(it - xs.begin()), 1, xs.size() - 1);
  const double f = (x - xs[j - 1]) / (xs[j] - xs[j - 1]);
  return ys[j - 1] + f * (ys[j] - ys[j - 1]);
}

double active_start(const DistributedModel& m, const PlantLayout& lay) {
  if (lay.all_locked) return m.spec.length;  // no free interval (first_free names no node)
  return lay.neumann_left ? 0.0 : m.s(lay.first_free - 1);
}

}  // namespace

std::array<Eigen::VectorXd, 2> literal_target(const DistributedModel& m, int layout, const TargetShapeSpec& t,
                                              const std::array<Eigen::VectorXd, 2>& w_now) {
  const PlantLayout& lay = m.layouts.at(layout);
  const double l = m.spec.length, sa = active_start(m, lay);
  // all locked: first_free = 0 names no node (the target is the current shape, nothing moves)
  const int a_node = lay.all_locked ? m.n_nodes : (lay.neumann_left ? 0 : lay.first_free - 1);
  std::array<Eigen::VectorXd, 2> lit = w_now;
  for (int ch = 0; ch < m.n_channels; ++ch) {
    for (int i = a_node; i < m.n_nodes; ++i) {
      const double s = m.s(i);
      double val = kRest;
      switch (t.kind) {
        case TargetShapeSpec::Kind::kConstantCurvature:
          val = (t.relative ? w_now[ch](a_node) : kRest) + t.kappa[ch] * (t.relative ? s - sa : s);
          break;
        case TargetShapeSpec::Kind::kVertebrae: {
          // theta_i^d at s_i = i l / n, i = 1..n, with omega_r at s = 0
          const auto& vals = ch == 0 ? t.theta : t.q;
          if (vals.empty()) break;
          std::vector<double> xs{0.0}, ys{kRest};
          const double n = static_cast<double>(vals.size());
          for (std::size_t k = 0; k < vals.size(); ++k) {
            xs.push_back(static_cast<double>(k + 1) * l / n);
            ys.push_back(vals[k]);
          }
          val = interp(xs, ys, s);
          break;
        }
        case TargetShapeSpec::Kind::kTable: {
          const auto& vals = ch == 0 ? t.theta : t.q;
          if (!vals.empty()) val = interp(t.s, vals, s);
          break;
        }
      }
      lit[ch](i) = val;
    }
  }
  return lit;
}

Theorem1Design design_theorem1(const DistributedModel& m, int layout, const AngleNetworkModel& net,
                               const ControllerSpec& c, const std::array<Eigen::VectorXd, 2>& w_now) {
  Theorem1Design d;
  const PlantLayout& lay = m.layouts.at(layout);
  const double sa = lay.all_locked ? m.spec.length : active_start(m, lay);
  d.omega_lit = literal_target(m, layout, c.target, w_now);
  d.gains.n_channels = m.n_channels;
  d.gains.k1 = c.k1;
  d.gains.k2 = c.k2;
  d.gains.G = net.G;
  d.gains.chi_bar = net.chi_bar;
  for (double ci : net.chi_int) d.gains.used.push_back(ci > 0.0);
  if (net.wsv.size() != m.n_nodes)
    throw std::invalid_argument("design_theorem1: the network has " + std::to_string(net.wsv.size()) +
                                " weights, expected one per design node (" + std::to_string(m.n_nodes) + ")");
  if (!(net.chi_bar > 0) || !std::isfinite(net.G)) {
    d.message = "no sensor weight reaches s_b = " + format_number(net.domain_end) +
                ", the end of the free interval where the tip couple acts (chi(s_b) = 0): law (4.2) is undefined";
    return d;
  }
  for (int ch = 0; ch < m.n_channels; ++ch) {
    d.wsv_lit[ch] = net.wsv.dot(d.omega_lit[ch]);
    const auto& lit = d.omega_lit[ch];
    const int N = m.n_nodes - 1;
    d.kappa_lit_tip[ch] = (3.0 * lit(N) - 4.0 * lit(N - 1) + lit(N - 2)) / (2.0 * m.ds);
    // mean curvature over the free interval [s_a, s_b] (s_b = s(last_free): the tip, or a distal lock)
    const int a_node = std::max(0, lay.neumann_left ? 0 : lay.first_free - 1);
    const int b_node = lay.all_locked ? N : lay.last_free;
    d.kappa_target[ch] = (lit(b_node) - lit(a_node)) / std::max(m.s(b_node) - sa, 1e-12);
  }
  // desired state
  auto equilibrium = [&](const Channels& tau, std::array<Eigen::VectorXd, 2>& w) {
    w = w_now;
    const StaticResult r = solve_static(m, layout, tau, w);
    if (!r.ok) d.message = "desired state: " + r.message;
    return r.ok;
  };
  Channels tau_d{0.0, 0.0};
  switch (c.desired) {
    case DesiredMode::kLiteral:
      for (int ch = 0; ch < m.n_channels; ++ch) tau_d[ch] = m.params[ch].EI * d.kappa_lit_tip[ch];
      d.omega_d = d.omega_lit;
      break;
    case DesiredMode::kTipEquilibrium:
      for (int ch = 0; ch < m.n_channels; ++ch) tau_d[ch] = m.params[ch].EI * d.kappa_lit_tip[ch];
      if (!equilibrium(tau_d, d.omega_d)) return d;
      break;
    case DesiredMode::kWsvEquilibrium: {
      // secant on F(tau) = omega~(omega^d(tau)) - omega~(omega^lit), per channel (coupled only via gravity)
      std::array<Eigen::VectorXd, 2> w;
      Channels t0{0.0, 0.0}, t1{0.0, 0.0}, f0{0.0, 0.0}, f1{0.0, 0.0};
      if (!equilibrium(t0, w)) return d;
      for (int ch = 0; ch < m.n_channels; ++ch) {
        f0[ch] = net.wsv.dot(w[ch]) - d.wsv_lit[ch];
        t1[ch] = m.params[ch].EI * d.kappa_lit_tip[ch];
        if (t1[ch] == 0.0) t1[ch] = 0.1 * m.params[ch].EI;
      }
      bool converged = false;
      for (int it = 0; it < 60 && !converged; ++it) {
        if (!equilibrium(t1, w)) return d;
        converged = true;
        Channels t2 = t1;
        for (int ch = 0; ch < m.n_channels; ++ch) {
          f1[ch] = net.wsv.dot(w[ch]) - d.wsv_lit[ch];
          if (std::abs(f1[ch]) > 1e-13 && f1[ch] != f0[ch]) {
            t2[ch] = t1[ch] - f1[ch] * (t1[ch] - t0[ch]) / (f1[ch] - f0[ch]);
            converged = false;
          }
        }
        t0 = t1;
        f0 = f1;
        t1 = t2;
      }
      if (!converged) {
        d.message = "desired state: the secant iteration for tau_d did not converge in 60 iterations";
        return d;
      }
      // the loop also stops when the secant stagnates (F(t1) == F(t0), a torque that no longer moves the WSV):
      // success only if the residual is small (as in design_theorem2)
      for (int ch = 0; ch < m.n_channels; ++ch) {
        if (std::abs(f0[ch]) > 1e-9) {
          d.message = std::string("desired state: the secant iteration for tau_d stagnated (channel ") +
                      (ch == 0 ? "theta" : "q") + ": the WSV does not move with the torque, F(tau) = " +
                      format_number(f0[ch]) + " rad at tau = " + format_number(t0[ch]) +
                      " N m); the network's weight on the free interval is too small to reach the target";
          return d;
        }
      }
      tau_d = t0;
      d.omega_d = w;
      break;
    }
  }
  d.gains.tau_d = tau_d;
  for (int ch = 0; ch < m.n_channels; ++ch) d.gains.wsv_d[ch] = net.wsv.dot(d.omega_d[ch]);
  d.ok = true;
  return d;
}

Theorem2Design design_theorem2(const DistributedModel& m, int layout, const ControllerSpec& c,
                               const std::array<Eigen::VectorXd, 2>& w_now, const Eigen::VectorXd* reading) {
  Theorem2Design d;
  const PlantLayout& lay = m.layouts.at(layout);
  const double la = lay.all_locked ? 0.0 : m.spec.length - active_start(m, lay);
  d.active_length = la;
  d.gains.n_channels = m.n_channels;
  d.gains.K1 = c.k1;
  d.gains.K2 = c.k2;
  d.gains.kappa_d = c.kappa_tip;
  d.gains.source = c.film_segment;
  if (c.tau_desired == TauDesired::kEquilibrium) {
    if (reading == nullptr || reading->size() != m.n_nodes)
      throw std::invalid_argument("design_theorem2: kEquilibrium needs the sensor functional over the design nodes");
    // secant on F(tau) = reading . omega_static(tau) - kappa_d, theta channel (q: EI kappa_d)
    Channels t0{0.0, 0.0}, t1{m.params[0].EI * c.kappa_tip[0], m.params[1].EI * c.kappa_tip[1]};
    if (t1[0] == 0.0) t1[0] = 0.1 * m.params[0].EI;
    auto F = [&](const Channels& tau, double& f) {
      std::array<Eigen::VectorXd, 2> w = w_now;
      const StaticResult r = solve_static(m, layout, tau, w);
      if (!r.ok) d.message = "desired torque: " + r.message;
      f = reading->dot(w[0]) - c.kappa_tip[0];
      return r.ok;
    };
    double f0 = 0.0, f1 = 0.0;
    if (!F(t0, f0) || !F(t1, f1)) return d;
    for (int it = 0; it < 60 && std::abs(f1) > 1e-12 && f1 != f0; ++it) {
      const double t2 = t1[0] - f1 * (t1[0] - t0[0]) / (f1 - f0);
      t0 = t1;
      f0 = f1;
      t1[0] = t2;
      if (!F(t1, f1)) return d;
    }
    if (std::abs(f1) > 1e-9) {
      d.message = "desired torque: the secant iteration did not reach the sensor target (residual " +
                  std::to_string(f1) + " rad/m)";
      return d;
    }
    d.gains.tau_d = t1;
    d.ok = true;
    return d;
  }
  for (int ch = 0; ch < m.n_channels; ++ch) {
    if (c.tau_desired == TauDesired::kPde) {
      d.gains.tau_d[ch] = m.params[ch].EI * c.kappa_tip[ch];
    } else {
      // (A3.1): h_d is h at s = l on the assumed shape omega = omega(s_a) + kappa'_d (s - s_a)^2 / 2
      const double kp = la > 0 ? c.kappa_tip[ch] / la : 0.0;
      DistributedData tmp;
      tmp.layout = layout;
      tmp.w = w_now;
      tmp.h = {Eigen::VectorXd::Zero(m.n_nodes), Eigen::VectorXd::Zero(m.n_nodes)};
      const int a_node = lay.neumann_left ? 0 : std::max(0, lay.first_free - 1);
      for (int c2 = 0; c2 < m.n_channels; ++c2) {
        const double kp2 = la > 0 ? c.kappa_tip[c2] / la : 0.0;
        for (int i = a_node; i < m.n_nodes; ++i) {
          const double x = m.s(i) - m.s(a_node);
          tmp.w[c2](i) = w_now[c2](a_node) + 0.5 * kp2 * x * x;
        }
      }
      compute_gravity(m, tmp);
      const double h_d = tmp.h[ch](m.n_nodes - 1);
      d.gains.tau_d[ch] = -la * (0.5 * m.sigma_c * la * la * m.params[ch].c * kp + h_d);
    }
  }
  d.ok = true;
  return d;
}

}  // namespace tentacle
