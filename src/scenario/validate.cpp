// validate(): the semantic rules of validate.hpp, grouped by section of the scenario file.
#include "tentacle/scenario/validate.hpp"

#include "tentacle/plant/chain/chain_from_spec.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <set>

#include "checks.hpp"
#include "tentacle/plant/contact_objects.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/sensing/sensing_domain.hpp"

namespace tentacle {
namespace {

using checks::list_text;
using checks::multiple_of_dt;
using checks::non_negative;
using checks::positive;

bool world_fields_ok(const ScenarioSpec& spec);

// What the rules of one section need to know about the rest of the spec.
struct Context {
  const ScenarioSpec& spec;
  double l;       // plant.length
  bool l_ok;      // finite and > 0
  double dt;      // integrator.dt
  bool dt_ok;
  bool external_ok = false;  // ValidateOptions::external_controllers
};

std::string fmt_interval(double a, double b) { return list_text(std::vector<double>{a, b}); }

// A table s -> (theta, q) (initial shape, target shape): s strictly increasing, covering [0, l].
void check_table(Diagnostics& d, const Context& c, const std::string& prefix, const std::vector<double>& s,
                 const std::vector<double>& theta, const std::vector<double>& q) {
  if (s.size() < 2) d.add(prefix + ".s", list_text(s), "must have at least 2 points");
  const bool inc = checks::increasing(d, prefix + ".s", s);
  if (inc && s.size() >= 2 && c.l_ok && std::isfinite(s.front()) && std::isfinite(s.back()) &&
      (s.front() > 1e-12 * c.l || s.back() < c.l * (1 - 1e-12)))
    d.add(prefix + ".s", list_text(s), "must cover " + fmt_interval(0, c.l) + " (plant.length = " + format_number(c.l) + ")");
  const std::string n = std::to_string(s.size());
  if (theta.size() != s.size())
    d.add(prefix + ".theta", list_text(theta), "must have as many values as " + prefix + ".s (" + n + ")");
  if (!q.empty() && q.size() != s.size())
    d.add(prefix + ".q", list_text(q), "must be empty or have as many values as " + prefix + ".s (" + n + ")");
}

void check_channel(Diagnostics& d, const std::string& prefix, const ChannelParams& p) {
  positive(d, prefix + ".I_rho", p.I_rho);
  positive(d, prefix + ".EI", p.EI);
  non_negative(d, prefix + ".b", p.b);
  non_negative(d, prefix + ".c", p.c);
}

void check_segments(Diagnostics& d, const Context& c, const PlantSpec& p) {
  const auto& seg = p.segments;
  if (seg.empty()) return d.add("plant.segments", "[]", "must list the segment ends s_1 < ... < s_K = plant.length");
  for (std::size_t k = 0; k < seg.size(); ++k) positive(d, "plant.segments[" + std::to_string(k) + "]", seg[k]);
  checks::increasing(d, "plant.segments", seg);
  if (!c.l_ok || !std::isfinite(seg.back())) return;
  if (std::abs(seg.back() - c.l) > 1e-12 * c.l)
    d.add("plant.segments", list_text(seg), "the last segment end must equal plant.length = " + format_number(c.l));
  if (p.nodes < 1) return;
  for (std::size_t k = 0; k < seg.size(); ++k) {
    const double r = seg[k] * p.nodes / c.l;
    if (std::isfinite(r) && std::abs(r - std::round(r)) > 1e-9)
      d.add("plant.segments[" + std::to_string(k) + "]", format_number(seg[k]),
            "must lie on a grid node (s * nodes / length = " + format_number(r) + " is not an integer)");
  }
}

// Normalising the direction divides by its norm: a squared norm that overflows or underflows would
// silently turn gravity off or into NaN (plant/chain/chain_from_spec.cpp normalises it).
void check_gravity_direction(Diagnostics& d, const std::vector<double>& g) {
  if (g.size() != 3 || !std::all_of(g.begin(), g.end(), [](double x) { return std::isfinite(x); })) return;
  const double n2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  if (n2 != 0.0 && !(std::isfinite(n2) && n2 >= std::numeric_limits<double>::min()))
    d.add("plant.chain.gravity_direction", list_text(g),
          "its squared norm " + std::string(std::isfinite(n2) ? "underflows" : "overflows") +
              ", so normalising it loses the direction (scale it towards 1)");
}

void check_plant(Diagnostics& d, const Context& c) {
  const PlantSpec& p = c.spec.plant;
  if (p.kind == PlantKind::kChain) {
    // the chain's own rules (plant/chain/chain_model.hpp), once its pose vectors are usable and its size bounded
    const Diagnostics pose = validate_chain_pose(p);
    d.append(pose);
    const bool links_ok = p.vertebrae < 0 || static_cast<unsigned long long>(p.vertebrae) <= c.spec.limits.max_links;
    if (!links_ok)
      d.add("plant.vertebrae", std::to_string(p.vertebrae),
            "must be <= limits.max_links = " + std::to_string(c.spec.limits.max_links) + " (the chain's rigid links)");
    check_gravity_direction(d, p.chain.gravity_direction);
    if (pose.ok() && links_ok && c.l_ok && !p.segments.empty()) {
      const bool loads_ok = std::all_of(c.spec.loads.begin(), c.spec.loads.end(), [](const LoadSpec& x) { return x.force.size() == 3; });
      d.append(validate_chain(chain_spec(p), chain_geometry(p, loads_ok ? c.spec.loads : std::vector<LoadSpec>{}, world_objects_convertible(c.spec.world) && world_fields_ok(c.spec) ? &c.spec.world : nullptr)));
    }
  }
  positive(d, "plant.length", p.length);
  if (p.dimension != 2 && p.dimension != 3) d.add("plant.dimension", std::to_string(p.dimension), "must be 2 or 3");
  if (p.c_sign != 1 && p.c_sign != -1) d.add("plant.c_sign", std::to_string(p.c_sign), "must be +1 or -1");
  check_channel(d, "plant.theta", p.theta);
  check_channel(d, "plant.q", p.q);
  non_negative(d, "plant.rho_b", p.rho_b);
  non_negative(d, "plant.g", p.g);
  non_negative(d, "plant.area", p.area);
  if (p.nodes < 8 || static_cast<unsigned long long>(p.nodes) > c.spec.limits.max_nodes)
    d.add("plant.nodes", std::to_string(p.nodes),
          "must be in [8, " + std::to_string(c.spec.limits.max_nodes) + "] (the upper bound is limits.max_nodes)");
  if (p.vertebrae < 1) d.add("plant.vertebrae", std::to_string(p.vertebrae), "must be >= 1");
  check_segments(d, c, p);
  const InitialShapeSpec& ini = p.initial;
  if (ini.kind == InitialShapeSpec::Kind::kMode && ini.mode < 1)
    d.add("plant.initial.mode", std::to_string(ini.mode), "must be >= 1");
  if (ini.kind == InitialShapeSpec::Kind::kTable) check_table(d, c, "plant.initial", ini.s, ini.theta, ini.q);
  // warning: a constant-curvature start the grid does not resolve (the runtime kind under_resolved_shape)
  if (ini.kind == InitialShapeSpec::Kind::kConstantCurvature && p.kind == PlantKind::kDistributed && c.l_ok &&
      p.nodes >= 8)
    for (int ch = 0; ch < 2; ++ch)
      if (std::abs(ini.kappa[ch]) * c.l / p.nodes > 0.5)
        d.add_warning("plant.initial.kappa[" + std::to_string(ch) + "]", format_number(ini.kappa[ch]),
                      "turns more than 0.5 rad between neighbouring nodes (|kappa| l / plant.nodes = " +
                          format_number(std::abs(ini.kappa[ch]) * c.l / p.nodes) +
                          "): the grid does not resolve the arm; raise plant.nodes");
}

void check_sampling(Diagnostics& d, const Context& c, const std::string& prefix, const SamplingSpec& s) {
  if (non_negative(d, prefix + ".rate_hz", s.rate_hz) && s.rate_hz > 0 && c.dt_ok) {
    const double period = 1.0 / s.rate_hz;
    if (!checks::is_multiple(period, c.dt, 1))
      d.add(prefix + ".rate_hz", format_number(s.rate_hz),
            "the sample period 1/rate_hz = " + format_number(period) +
                " s must be a positive integer multiple of integrator.dt = " + format_number(c.dt));
  }
  if (non_negative(d, prefix + ".delay", s.delay)) multiple_of_dt(d, prefix + ".delay", s.delay, c.dt, c.dt_ok, 0);
  non_negative(d, prefix + ".noise_std", s.noise_std);
  non_negative(d, prefix + ".rate_noise_std", s.rate_noise_std);
  non_negative(d, prefix + ".quantization", s.quantization);
}

void check_sensors(Diagnostics& d, const Context& c) {
  const AngleNetworkSpec& a = c.spec.sensors.angle_network;
  const std::string an = "sensors.angle_network";
  const auto& xi = a.positions;
  // a disabled network is not compiled: its positions and width are not checked
  if (a.enabled && xi.empty()) d.add(an + ".positions", "[]", "must list at least one sensor position");
  if (a.enabled && xi.size() > c.spec.limits.max_sensors)
    d.add(an + ".positions", std::to_string(xi.size()) + " positions",
          "must list at most limits.max_sensors = " + std::to_string(c.spec.limits.max_sensors));
  for (std::size_t i = 0; i < xi.size() && c.l_ok && a.enabled; ++i)
    if (std::isfinite(xi[i]) && (xi[i] < 0 || xi[i] > c.l))
      d.add(an + ".positions[" + std::to_string(i) + "]", format_number(xi[i]),
            "must be in " + fmt_interval(0, c.l) + " (plant.length)");
  if (a.enabled) checks::increasing(d, an + ".positions", xi);
  const bool w_ok = a.enabled && positive(d, an + ".width", a.width);
  // a weight narrower than one grid interval is not resolved (its discrete integrals vanish: design_failed)
  const int nodes = c.spec.plant.nodes;
  if (w_ok && c.l_ok && nodes >= 8 && a.width < c.l / nodes)
    d.add(an + ".width", format_number(a.width),
          "must be >= one grid interval plant.length / plant.nodes = " + format_number(c.l / nodes) +
              " (a narrower weight is not resolved by the grid)");
  // Lambda = pi^2 / width^2 (3.11) must be a normal positive number, as the certificates and laws use it
  if (w_ok) {
    const double Lambda = std::numbers::pi * std::numbers::pi / (a.width * a.width);
    if (!(std::isfinite(Lambda) && Lambda >= std::numeric_limits<double>::min()))
      d.add(an + ".width", format_number(a.width),
            "gives Lambda = pi^2 / width^2 = " + format_number(Lambda) + ", not a usable positive number");
  }
  // (4.2) divides by chi(l): some cosine support |s - xi_i| < w/2 must contain the tip (spec §4.1).
  const bool finite = std::all_of(xi.begin(), xi.end(), [](double x) { return std::isfinite(x); });
  const bool reaches = std::any_of(xi.begin(), xi.end(), [&](double x) { return std::abs(c.l - x) < a.width / 2; });
  if (a.enabled && w_ok && c.l_ok && finite && !xi.empty() && !reaches)
    d.add(an + ".positions", list_text(xi),
          "no sensor weight reaches the tip s = l (chi(l) = 0), law (4.2) is undefined");
  check_sampling(d, c, an + ".sampling", a.sampling);

  const TipCurvatureSpec& t = c.spec.sensors.tip_curvature;
  if (std::isfinite(t.length) && c.l_ok && (t.length < 0 || t.length > c.l))
    d.add("sensors.tip_curvature.length", format_number(t.length),
          "must be in " + fmt_interval(0, c.l) + " (0 = one vertebra, plant.length / plant.vertebrae)");
  check_sampling(d, c, "sensors.tip_curvature.sampling", t.sampling);
  non_negative(d, "sensors.film.rate_filter", c.spec.sensors.film.rate_filter);
  check_sampling(d, c, "sensors.film.sampling", c.spec.sensors.film.sampling);
}

// timing continuous: the sensor the law reads must be exact and undelayed (spec §6).
void check_ideal(Diagnostics& d, const std::string& field, const std::string& sensor, const SamplingSpec& s) {
  const std::pair<const char*, double> items[] = {{"rate_hz", s.rate_hz}, {"delay", s.delay}, {"noise_std", s.noise_std},
                                                   {"rate_noise_std", s.rate_noise_std}, {"quantization", s.quantization}};
  for (const auto& [name, v] : items)
    if (v != 0)
      d.add(field, "continuous",
            "needs an ideal sensor, but " + sensor + ".sampling." + name + " = " + format_number(v) +
                " (must be 0; use timing sampled)");
}

void check_controller(Diagnostics& d, const Context& c, const std::string& prefix, const ControllerSpec& k) {
  for (std::size_t i = 0; i < 2; ++i) {
    non_negative(d, prefix + ".k1[" + std::to_string(i) + "]", k.k1[i]);
    non_negative(d, prefix + ".k2[" + std::to_string(i) + "]", k.k2[i]);
  }
  // rate_hz matters only to a sampled controller (a phase without one is not limited by it)
  const bool sampled_law = k.kind == ControllerKind::kExternal ||
                           (k.kind != ControllerKind::kNone && k.timing == ControlTiming::kSampled);
  if (sampled_law && positive(d, prefix + ".rate_hz", k.rate_hz) && c.dt_ok) {
    const double period = 1.0 / k.rate_hz;
    if (!checks::is_multiple(period, c.dt, 1))
      d.add(prefix + ".rate_hz", format_number(k.rate_hz),
            "the control period 1/rate_hz = " + format_number(period) +
                " s must be a positive integer multiple of integrator.dt = " + format_number(c.dt));
  }
  non_negative(d, prefix + ".torque_limit", k.torque_limit);
  non_negative(d, prefix + ".torque_rate_limit", k.torque_rate_limit);
  non_negative(d, prefix + ".M", k.M);

  const SensorsSpec& sensors = c.spec.sensors;
  const bool t1 = k.kind == ControllerKind::kTheorem1, t2 = k.kind == ControllerKind::kTheorem2;
  if (k.kind == ControllerKind::kExternal) {
    if (k.timing == ControlTiming::kContinuous)
      d.add(prefix + ".timing", "continuous", "an external controller runs sampled (timing sampled)");
    if (!c.external_ok)
      d.add(prefix + ".kind", "external",
            "needs a Controller supplied by the caller of the C++ API (make_data(model, ExternalControllers)); "
            "the command line cannot supply one");
  }
  if (t1 && !sensors.angle_network.enabled)
    d.add(prefix + ".kind", "theorem1", "needs sensors.angle_network.enabled = true (law (4.2) reads the network)");
  const bool chain = c.spec.plant.kind == PlantKind::kChain;
  const int K = static_cast<int>(c.spec.plant.segments.size());
  if (t2 && k.film_segment == 0 && !sensors.tip_curvature.enabled)
    d.add(prefix + ".kind", "theorem2", "needs sensors.tip_curvature.enabled = true (law (4.5) reads the tip curvature)");
  if (k.film_segment < 0 || k.film_segment > K)
    d.add(prefix + ".film_segment", std::to_string(k.film_segment),
          "must be 0 (the tip curvature sensor) or a segment index in 1.." + std::to_string(K));
  else if (k.film_segment > 0 && !chain)
    d.add(prefix + ".film_segment", std::to_string(k.film_segment),
          "thick-film sensors exist on the vertebra chain only (plant.kind = chain)");
  if (chain && (t1 || t2) && k.timing == ControlTiming::kContinuous)
    d.add(prefix + ".timing", "continuous",
          "the vertebra chain runs its controller sampled (timing sampled): the continuous law is an idealisation "
          "of the distributed plant's implicit integrator");
  if (k.timing == ControlTiming::kContinuous && (t1 || t2)) {
    if (t1) check_ideal(d, prefix + ".timing", "sensors.angle_network", sensors.angle_network.sampling);
    if (t2) check_ideal(d, prefix + ".timing", "sensors.tip_curvature", sensors.tip_curvature.sampling);
    if (k.torque_limit != 0 || k.torque_rate_limit != 0)
      d.add(prefix + ".timing", "continuous",
            "needs torque_limit = 0 and torque_rate_limit = 0 (torque limits need timing sampled)");
  }
  if (!t1) return;
  const TargetShapeSpec& tg = k.target;
  if (tg.kind == TargetShapeSpec::Kind::kVertebrae) {
    if (tg.theta.empty()) d.add(prefix + ".target.theta", "[]", "must list theta_i^d, i = 1..n (target kind vertebrae)");
    if (!tg.q.empty() && tg.q.size() != tg.theta.size())
      d.add(prefix + ".target.q", list_text(tg.q),
            "must be empty or have as many values as " + prefix + ".target.theta (" + std::to_string(tg.theta.size()) + ")");
  }
  if (tg.kind == TargetShapeSpec::Kind::kTable) check_table(d, c, prefix + ".target", tg.s, tg.theta, tg.q);
}

void check_torque(Diagnostics& d, const std::string& prefix, const TorqueScheduleSpec& t) {
  using K = TorqueScheduleSpec::Kind;
  if (t.kind == K::kStep) non_negative(d, prefix + ".at", t.at);
  if (t.kind == K::kRamp && std::isfinite(t.start) && std::isfinite(t.end) && !(t.end > t.start))
    d.add(prefix + ".end", format_number(t.end), "must be > " + prefix + ".start = " + format_number(t.start));
}

void check_phases(Diagnostics& d, const Context& c) {
  const auto& phases = c.spec.phases;
  if (phases.empty()) d.add("phases", "[]", "must list at least one phase");
  const int K = static_cast<int>(c.spec.plant.segments.size());
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const std::string p = "phases[" + std::to_string(i) + "]";
    const PhaseSpec& ph = phases[i];
    if (positive(d, p + ".duration", ph.duration)) multiple_of_dt(d, p + ".duration", ph.duration, c.dt, c.dt_ok, 1);
    const std::size_t n_before_lock = d.items().size();
    check_lock_pattern(d, p + ".locked", ph.locked, K);
    // a controlled phase's sensors must see the free interval [s_a, s_b] (sensing/sensing_domain.hpp)
    if (d.items().size() == n_before_lock && K > 0 && std::is_sorted(c.spec.plant.segments.begin(), c.spec.plant.segments.end()))
      check_phase_sensing(d, c.spec, ph, p + ".controller");
    if (!ph.pressure.empty() && static_cast<int>(ph.pressure.size()) != K)
      d.add(p + ".pressure", list_text(ph.pressure),
            "must be empty or give one pressure per segment (" + std::to_string(K) + ")");
    for (std::size_t j = 0; j < ph.pressure.size(); ++j) {
      non_negative(d, p + ".pressure[" + std::to_string(j) + "]", ph.pressure[j]);
      const double pmax = c.spec.plant.chain.pneumatic.max_pressure;
      if (ph.pressure[j] > pmax)  // the supply cannot give more: an input error, not a silent clamp
        d.add(p + ".pressure[" + std::to_string(j) + "]", format_number(ph.pressure[j]),
              "must be <= plant.chain.pneumatic.max_pressure = " + format_number(pmax) + " (the supply pressure, Pa)");
    }
    check_torque(d, p + ".torque", ph.torque);
    check_controller(d, c, p + ".controller", ph.controller);
  }
}

void check_output(Diagnostics& d, const Context& c) {
  const OutputSpec& o = c.spec.output;
  if (non_negative(d, "output.sample_every", o.sample_every) && o.sample_every > 0)
    multiple_of_dt(d, "output.sample_every", o.sample_every, c.dt, c.dt_ok, 1);
  non_negative(d, "output.snapshot_every", o.snapshot_every);
  non_negative(d, "world.cylinder.radius", c.spec.world.cylinder.radius);
  double total = 0.0;
  for (const auto& ph : c.spec.phases) total += ph.duration;
  if (!std::isfinite(total)) return;
  for (std::size_t j = 0; j < o.snapshots.size(); ++j)
    if (std::isfinite(o.snapshots[j]) && (o.snapshots[j] < 0 || o.snapshots[j] > total))
      d.add("output.snapshots[" + std::to_string(j) + "]", format_number(o.snapshots[j]),
            "must be in " + fmt_interval(0, total) + " (the total duration of the phases, s)");
}

// ---- bounded runs (docs/input_limits.md): sizes computed in double, compared before any integer conversion ----

// x / dt in steps, when both are usable (dt > 0, x >= 0, both inside the magnitude bounds); else
// nullopt (other rules report them).
std::optional<double> steps_of(double x, const Context& c) {
  if (!c.dt_ok || !std::isfinite(x) || x < 0 || (x != 0 && (x < checks::kMinMagnitude || x > checks::kMaxMagnitude)))
    return std::nullopt;
  return std::round(x / c.dt);
}

std::string count_text(double n) {
  return n < 1e15 ? std::to_string(static_cast<unsigned long long>(n)) : format_number(n);
}

void check_limits(Diagnostics& d, const Context& c) {
  const LimitsSpec& L = c.spec.limits;
  constexpr unsigned long long kExact = 1ULL << 53;  // counts are computed in double: exact below 2^53
  const std::pair<const char*, unsigned long long> limits[] = {
      {"max_steps", L.max_steps}, {"max_rows", L.max_rows}, {"max_snapshot_rows", L.max_snapshot_rows},
      {"max_nodes", L.max_nodes}, {"max_links", L.max_links}, {"max_phases", L.max_phases},
      {"max_sensors", L.max_sensors}, {"max_sensor_weights", L.max_sensor_weights}};
  bool ok = true;
  for (const auto& [key, v] : limits)
    if (v < 1 || v > kExact) {
      d.add(std::string("limits.") + key, std::to_string(v), "must be in [1, 2^53 = " + std::to_string(kExact) + "]");
      ok = false;
    }
  if (!ok) return;
  const auto max_steps = static_cast<double>(L.max_steps);
  // a period in steps becomes an int counter in the run: bounded by max_steps and by 2^31 - 1
  const double max_period = std::min(max_steps, static_cast<double>(std::numeric_limits<int>::max()));
  auto period = [&](const std::string& field, double x) {
    const auto k = steps_of(x, c);
    if (k && *k > max_period)
      d.add(field, format_number(x),
            "is " + count_text(*k) + " steps of integrator.dt = " + format_number(c.dt) + ", above " +
                (max_period < max_steps ? std::string("2^31 - 1") : "limits.max_steps = " + std::to_string(L.max_steps)));
  };

  const auto& phases = c.spec.phases;
  if (phases.size() > L.max_phases)
    d.add("phases", std::to_string(phases.size()) + " phases",
          "must list at most limits.max_phases = " + std::to_string(L.max_phases));
  double total = 0.0;  // steps, each phase's count checked first, so the sum stays exact
  bool total_ok = c.dt_ok;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const auto k = steps_of(phases[i].duration, c);
    if (!k) {
      total_ok = false;
      continue;
    }
    if (*k > max_steps) {
      d.add("phases[" + std::to_string(i) + "].duration", format_number(phases[i].duration),
            "takes " + count_text(*k) + " steps of integrator.dt = " + format_number(c.dt) +
                ", above limits.max_steps = " + std::to_string(L.max_steps));
      total_ok = false;
      continue;
    }
    total += *k;
    const std::string pc = "phases[" + std::to_string(i) + "].controller";
    if (phases[i].controller.timing == ControlTiming::kSampled && std::isfinite(phases[i].controller.rate_hz) &&
        phases[i].controller.rate_hz > 0)
      period(pc + ".rate_hz", 1.0 / phases[i].controller.rate_hz);
  }
  if (total_ok && total > max_steps)
    d.add("phases", count_text(total) + " steps",
          "the phases take " + count_text(total) + " steps of integrator.dt = " + format_number(c.dt) +
              " in all, above limits.max_steps = " + std::to_string(L.max_steps));
  total_ok = total_ok && total <= max_steps;
  // the chain splits each step into ceil(dt / max_substep) substeps (an int): they count as steps
  const double max_substep = c.spec.plant.chain.integrator.max_substep;
  if (c.spec.plant.kind == PlantKind::kChain && c.dt_ok && max_substep >= checks::kMinMagnitude) {
    const double sub = std::max(1.0, std::ceil(c.dt / max_substep - 1e-9));
    if (sub * total > max_steps || sub > max_period) {
      d.add("plant.chain.integrator.max_substep", format_number(max_substep),
            "splits each step of integrator.dt = " + format_number(c.dt) + " into " + count_text(sub) +
                " substeps: " + count_text(sub * total) + " in all, above limits.max_steps = " +
                std::to_string(L.max_steps));
      total_ok = false;
    }
  }

  const SensorsSpec& s = c.spec.sensors;
  const std::pair<std::string, const SamplingSpec*> samplings[] = {
      {"sensors.angle_network.sampling", &s.angle_network.sampling},
      {"sensors.tip_curvature.sampling", &s.tip_curvature.sampling},
      {"sensors.film.sampling", &s.film.sampling}};
  for (const auto& [prefix, sp] : samplings) {
    if (std::isfinite(sp->rate_hz) && sp->rate_hz > 0) period(prefix + ".rate_hz", 1.0 / sp->rate_hz);
    period(prefix + ".delay", sp->delay);
  }

  const OutputSpec& o = c.spec.output;
  period("output.sample_every", o.sample_every);
  period("output.snapshot_every", o.snapshot_every);
  if (!total_ok) return;
  // timeseries.csv: row 0, every `every` steps, and the last step
  const auto every = steps_of(o.sample_every, c);
  if (every && *every <= max_period) {
    const double rows = std::floor(total / std::max(1.0, *every)) + 2;
    if (rows > static_cast<double>(L.max_rows))
      d.add("output.sample_every", format_number(o.sample_every),
            "records " + count_text(rows) + " rows of timeseries.csv, above limits.max_rows = " +
                std::to_string(L.max_rows) + " (raise output.sample_every or the limit)");
  }
  // shapes.csv: one row per node (or link end) per snapshot
  const auto snap = steps_of(o.snapshot_every, c);
  if (snap && *snap <= max_period) {
    double count = static_cast<double>(o.snapshots.size());
    if (o.snapshot_every > 0) count += std::floor(total / std::max(1.0, *snap)) + 1;
    const double per = static_cast<double>(std::max(c.spec.plant.nodes, c.spec.plant.vertebrae)) + 1.0;
    if (count * per > static_cast<double>(L.max_snapshot_rows))
      d.add(o.snapshot_every > 0 ? "output.snapshot_every" : "output.snapshots",
            o.snapshot_every > 0 ? format_number(o.snapshot_every) : std::to_string(o.snapshots.size()) + " snapshots",
            "records " + count_text(count * per) + " rows of shapes.csv, above limits.max_snapshot_rows = " +
                std::to_string(L.max_snapshot_rows));
  }
  // compiled sensor weights: phases x sensors x (nodes + 1)
  if (s.angle_network.enabled && c.spec.plant.nodes > 0) {
    const double weights = static_cast<double>(phases.size()) * static_cast<double>(s.angle_network.positions.size()) *
                           (static_cast<double>(c.spec.plant.nodes) + 1.0);
    if (weights > static_cast<double>(L.max_sensor_weights))
      d.add("sensors.angle_network.positions", std::to_string(s.angle_network.positions.size()) + " positions",
            "with " + std::to_string(phases.size()) + " phases and plant.nodes = " + std::to_string(c.spec.plant.nodes) +
                " compiles " + count_text(weights) + " sensor weights, above limits.max_sensor_weights = " +
                std::to_string(L.max_sensor_weights));
  }
}

// world.objects and world.contact (docs/contact.md): the fields, then the arm's start against each object.
void check_world_fields(Diagnostics& d, const WorldSpec& w, int n_segments) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    const WorldObjectSpec& o = w.objects[i];
    const std::string at = "world.objects[" + std::to_string(i) + "].";
    const bool plane = o.kind == WorldObjectSpec::Kind::kPlane;
    for (const auto& [key, v] : {std::pair{"point", &o.point}, std::pair{"normal", &o.normal}, std::pair{"axis", &o.axis}})
      if (v->size() != 3) d.add(at + key, list_text(*v), "must have 3 components (x, y, z)");
    const auto& dir = plane ? o.normal : o.axis;
    if (dir.size() == 3 && !(std::hypot(dir[0], dir[1], dir[2]) > 0.0))
      d.add(at + (plane ? "normal" : "axis"), list_text(dir), "must not be the zero vector");
    if (!plane) positive(d, at + "radius", o.radius);
    if (o.kind == WorldObjectSpec::Kind::kCylinder) non_negative(d, at + "length", o.length);
    non_negative(d, at + "friction", o.friction);
    const std::string name = o.name.empty() ? "object" + std::to_string(i) : o.name;
    if (!std::all_of(name.begin(), name.end(), [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '_'; }))
      d.add(at + "name", o.name, "must use only a-z, 0-9 and _ (it names output columns)");
    else if (!names.insert(name).second)
      d.add(at + "name", name, "must be unique among world.objects");
  }
  const ContactSpec& cs = w.contact;
  if (cs.max_iterations < 1) d.add("world.contact.max_iterations", std::to_string(cs.max_iterations), "must be >= 1");
  positive(d, "world.contact.tolerance", cs.tolerance);
  if (std::isfinite(cs.drift_rate) && !(cs.drift_rate >= 0.0 && cs.drift_rate <= 1.0))
    d.add("world.contact.drift_rate", format_number(cs.drift_rate), "must be in [0, 1]");
  non_negative(d, "world.contact.margin", cs.margin);
  if (!cs.arm_radius.empty() && static_cast<int>(cs.arm_radius.size()) != n_segments)
    d.add("world.contact.arm_radius", list_text(cs.arm_radius),
          "must be empty or have one value per segment (" + std::to_string(n_segments) + ")");
  for (std::size_t k = 0; k < cs.arm_radius.size(); ++k)
    positive(d, "world.contact.arm_radius[" + std::to_string(k) + "]", cs.arm_radius[k]);
}

bool world_fields_ok(const ScenarioSpec& spec) {
  Diagnostics d;
  check_world_fields(d, spec.world, static_cast<int>(spec.plant.segments.size()));
  return d.ok();
}

// The arm's start (the initial shape's backbone at the vertebra joints; a kMode start is taken as straight) against
// every contact object: the base inside or touching an object, or the arm inside one, is an error; an arm that starts
// touching (gap within 1 um) a warning.
void check_world(Diagnostics& d, const Context& c) {
  const ScenarioSpec& sp = c.spec;
  const PlantSpec& p = sp.plant;
  check_world_fields(d, sp.world, static_cast<int>(p.segments.size()));
  bool any_contact = false;
  for (std::size_t i = 0; i < sp.world.objects.size(); ++i) {
    if (!sp.world.objects[i].contact) continue;
    any_contact = true;
    if (p.kind != PlantKind::kChain)
      d.add("world.objects[" + std::to_string(i) + "].contact", "true",
            "the distributed plant has no contact yet (docs/contact.md): use plant.kind = chain, or contact: false to "
            "draw the object only");
  }
  if (!any_contact || p.kind != PlantKind::kChain || !d.ok() || !c.l_ok || p.vertebrae < 2 ||
      static_cast<unsigned long long>(p.vertebrae) > sp.limits.max_links || !validate_chain_pose(p).ok() ||
      p.base_pose.position.size() != 3 || p.base_pose.rotation.size() != 3)
    return;
  const ChainGeometry g = chain_geometry(p, {}, &sp.world);
  const Eigen::Matrix3d rb = g.base_rotation;
  const Eigen::Vector3d pb = g.base_position;
  const int n = p.vertebrae;
  const double ds = c.l / n;
  const InitialShapeSpec& ini = p.initial;
  auto angles = [&](double s) -> std::pair<double, double> {
    const double h = std::numbers::pi / 2;
    if (ini.kind == InitialShapeSpec::Kind::kConstantCurvature) return {h + ini.kappa[0] * s, h + (p.dimension == 3 ? ini.kappa[1] * s : 0.0)};
    if (ini.kind == InitialShapeSpec::Kind::kTable && ini.s.size() >= 2 && ini.theta.size() == ini.s.size()) {
      std::size_t k = 1;
      while (k + 1 < ini.s.size() && ini.s[k] < s) ++k;
      const double a = (s - ini.s[k - 1]) / (ini.s[k] - ini.s[k - 1]);
      const double th = ini.theta[k - 1] + a * (ini.theta[k] - ini.theta[k - 1]);
      const double q = ini.q.size() == ini.s.size() && p.dimension == 3 ? ini.q[k - 1] + a * (ini.q[k] - ini.q[k - 1]) : h;
      return {th, q};
    }
    return {h, h};
  };
  std::vector<Eigen::Vector3d> joints(n + 1, pb);
  for (int j = 0; j < n; ++j) {
    const auto [th, q] = angles((j + 0.5) * ds);
    const Eigen::Vector3d t(std::cos(th) * std::sin(q), std::cos(q), std::sin(th) * std::sin(q));
    joints[j + 1] = joints[j] + ds * (rb * t);
  }
  std::vector<double> radius(n, p.chain.vertebra_radius);
  if (!g.arm_radius.empty())
    for (int j = 0; j < n; ++j) {
      std::size_t k = 0;
      while (k + 1 < p.segments.size() && (j + 0.5) * ds > p.segments[k]) ++k;
      radius[j] = g.arm_radius[std::min(k, g.arm_radius.size() - 1)];
    }
  int index = -1;
  for (std::size_t i = 0; i < sp.world.objects.size(); ++i) {
    if (!sp.world.objects[i].contact) continue;
    const ContactObject& o = g.objects[++index];
    const std::string at = "world.objects[" + std::to_string(i) + "]";
    const double base_gap = object_distance(o, pb) - radius[0];
    if (base_gap < 1e-6) {
      d.add(at, format_number(base_gap), "overlaps the arm's base (gap of the clamp point " + format_number(base_gap) +
                                             " m, the arm radius included): move the object or the base");
      continue;
    }
    double worst = std::numeric_limits<double>::infinity();
    int at_vertebra = 0;
    for (int j = 0; j < n; ++j) {
      const double gap = capsule_contact(o, joints[j], joints[j + 1], radius[j]).gap;
      if (gap < worst) worst = gap, at_vertebra = j;
    }
    if (worst < -1e-6)
      d.add(at, format_number(worst), "the arm starts inside the object (vertebra " + std::to_string(at_vertebra) +
                                          " penetrates by " + format_number(-worst) + " m): move the object or plant.initial");
    else if (worst < 1e-6)
      d.add_warning(at, format_number(worst), "the arm starts in contact with the object (vertebra " +
                                                  std::to_string(at_vertebra) + ")");
  }
}

// plant.base_pose (both plants) and the loads list (docs/loads.md).
void check_base_pose_and_loads(Diagnostics& d, const Context& c) {
  const PlantSpec& p = c.spec.plant;
  const auto& pose = p.base_pose;
  if (p.kind != PlantKind::kChain) {  // the chain's rules report the sizes (validate_chain_pose)
    if (pose.position.size() != 3) d.add("plant.base_pose.position", list_text(pose.position), "must have 3 components (x, y, z)");
    if (pose.rotation.size() != 3) d.add("plant.base_pose.rotation", list_text(pose.rotation), "must have 3 components (x, y, z)");
  }
  if (pose.rotation.size() == 3 && std::hypot(pose.rotation[0], pose.rotation[1], pose.rotation[2]) > 0.0) {
    if (p.kind != PlantKind::kChain && p.dimension == 2 && (pose.rotation[0] != 0.0 || pose.rotation[2] != 0.0))
      d.add("plant.base_pose.rotation", list_text(pose.rotation), "2-D arms move in the XZ plane: only a rotation about Y, [0, a, 0]");
    if (p.kind == PlantKind::kDistributed && p.gravity == GravityModel::kPaper)
      d.add("plant.base_pose.rotation", list_text(pose.rotation),
            "a rotated base needs plant.gravity = physical or off (the paper's h is not a weight with a direction)");
  }
  for (std::size_t i = 0; i < c.spec.loads.size(); ++i) {
    const LoadSpec& ld = c.spec.loads[i];
    const std::string f = "loads[" + std::to_string(i) + "]";
    if (ld.force.size() != 3) d.add(f + ".force", list_text(ld.force), "must have 3 components (x, y, z), world frame");
    if (!c.l_ok) continue;
    const std::string in = "must be in " + fmt_interval(0, c.l) + " (plant.length), or < 0 for the tip";
    if (ld.kind == LoadSpec::Kind::kPoint) {
      if (ld.s > c.l) d.add(f + ".s", format_number(ld.s), in);
      continue;
    }
    const double end = ld.s_end < 0.0 ? c.l : ld.s_end;
    if (!(ld.s_begin >= 0.0 && ld.s_begin < c.l)) d.add(f + ".s_begin", format_number(ld.s_begin), "must be in [0, plant.length)");
    if (ld.s_end > c.l) d.add(f + ".s_end", format_number(ld.s_end), in);
    else if (!(end > ld.s_begin)) d.add(f + ".s_end", format_number(ld.s_end), "must be > " + f + ".s_begin = " + format_number(ld.s_begin));
  }
}

}  // namespace

// Locked segments (spec §3.3): valid indices, no repeats, and a proximal run, a distal run or all.
// the rig runtime's safety rules (RigSpec): counts and thresholds
void check_rig(Diagnostics& d, const RigSpec& r) {
  const auto at_least = [&d](const char* key, int v, int lo) {
    if (v < lo) d.add(std::string("rig.") + key, std::to_string(v), "must be >= " + std::to_string(lo));
  };
  at_least("watchdog_periods", r.watchdog_periods, 1);
  at_least("recovery_periods", r.recovery_periods, 1);
  at_least("deadline_budget", r.deadline_budget, 0);
  at_least("stuck_frames", r.stuck_frames, 0);
  const auto non_negative = [&d](const char* key, double v) {
    if (std::isfinite(v) && v < 0.0) d.add(std::string("rig.") + key, format_number(v), "must be >= 0 (0 = off)");
  };
  non_negative("max_film_disagreement", r.max_film_disagreement);
  non_negative("max_reading_step", r.max_reading_step);
  non_negative("max_curvature_step", r.max_curvature_step);
  if (std::isfinite(r.current_limit) && r.current_limit < 0.0)
    d.add("rig.current_limit", format_number(r.current_limit), "must be >= 0 A (0 = plant.chain.motor.current_limit)");
  if (std::isfinite(r.lockstep_timeout) && r.lockstep_timeout <= 0.0)
    d.add("rig.lockstep_timeout", format_number(r.lockstep_timeout), "must be > 0 s");
}

void check_lock_pattern(Diagnostics& d, const std::string& prefix, const std::vector<int>& locked, int K) {
  bool ok = true;
  for (std::size_t j = 0; j < locked.size(); ++j)
    if (locked[j] < 1 || locked[j] > K) {
      d.add(prefix + "[" + std::to_string(j) + "]", std::to_string(locked[j]),
            "must be a segment index in 1.." + std::to_string(K));
      ok = false;
    }
  const std::set<int> set(locked.begin(), locked.end());
  if (set.size() != locked.size()) {
    d.add(prefix, list_text(locked), "must not repeat a segment");
    ok = false;
  }
  if (!ok || set.empty()) return;
  const int m = static_cast<int>(set.size());
  const bool proximal = *set.rbegin() == m;      // {1..m}
  const bool distal = *set.begin() == K - m + 1;  // {K-m+1..K}
  if (!proximal && !distal)
    d.add(prefix, list_text(locked),
          "the locked segments must be the first ones (proximal, e.g. [1]), the last ones (distal, e.g. [" +
              std::to_string(K) + "]) or all " + std::to_string(K) +
              ": the plant solves one free interval, which starts at the base or ends at the tip (spec §3.3)");
}


Diagnostics validate(const ScenarioSpec& spec) { return validate(spec, ValidateOptions{}); }

Diagnostics validate(const ScenarioSpec& spec, const ValidateOptions& options) {
  Diagnostics d;
  checks::finite_sweep(d, spec);
  // usable: finite, > 0 and inside the magnitude bounds (else the sweep reported it, once)
  const auto usable = [](double x) { return x >= checks::kMinMagnitude && x <= checks::kMaxMagnitude; };
  const Context c{spec, spec.plant.length, usable(spec.plant.length), spec.integrator.dt, usable(spec.integrator.dt),
                  options.external_controllers};
  check_plant(d, c);
  positive(d, "integrator.dt", spec.integrator.dt);
  positive(d, "integrator.max_angle", spec.integrator.max_angle);
  check_sensors(d, c);
  check_controller(d, c, "controller", spec.controller);
  check_phases(d, c);
  check_output(d, c);
  check_limits(d, c);
  check_base_pose_and_loads(d, c);
  check_world(d, c);
  check_rig(d, spec.rig);
  return checks::drop_inherited(d);
}

}  // namespace tentacle
