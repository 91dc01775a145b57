// check-gains: ScenarioSpec -> certificate targets -> reports (mapping documented in check_gains.hpp).
#include "tentacle/control/check_gains.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "certificate_internal.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sensing/sensing_domain.hpp"

namespace tentacle {

namespace {

void need(Diagnostics& d, const std::string& field, double v, bool strict) {
  internal::require_number(d, field, v, strict);
}

// Segment end points s_1 < ... < s_K (plant.segments, or {l}); problems go to d.
std::vector<double> segment_ends(const PlantSpec& plant, Diagnostics& d) {
  if (plant.segments.empty()) return {plant.length};
  for (std::size_t k = 0; k < plant.segments.size(); ++k) {
    const double prev = k == 0 ? 0.0 : plant.segments[k - 1];
    if (!(plant.segments[k] > prev) || !std::isfinite(plant.segments[k])) {
      d.add("plant.segments[" + std::to_string(k) + "]", format_number(plant.segments[k]),
            "must be finite and > " + format_number(prev) + " (strictly increasing from the base)");
    }
  }
  return plant.segments;
}

// Length of the unlocked segments of a phase.
double moving_length(const std::vector<double>& ends, const std::vector<int>& locked, const std::string& path,
                     Diagnostics& d) {
  const int n = static_cast<int>(ends.size());
  for (std::size_t i = 0; i < locked.size(); ++i) {
    if (locked[i] < 1 || locked[i] > n) {
      d.add(path + "[" + std::to_string(i) + "]", std::to_string(locked[i]),
            "must be a segment index in 1.." + std::to_string(n));
    }
  }
  double l = 0.0;
  for (int k = 1; k <= n; ++k) {
    if (std::find(locked.begin(), locked.end(), k) == locked.end()) {
      l += ends[static_cast<std::size_t>(k - 1)] - (k == 1 ? 0.0 : ends[static_cast<std::size_t>(k - 2)]);
    }
  }
  return l;
}

}  // namespace

std::vector<CertificateTarget> certificate_targets(const ScenarioSpec& spec, std::vector<std::string>* notes) {
  // The scenario's own rules, once (scenario/validate.hpp), not a second copy of them here; a spec
  // without phases is checked with its implicit phase (the scenario-level controller).
  {
    ScenarioSpec checked = spec;
    if (checked.phases.empty()) {
      checked.phases.emplace_back();
      checked.phases[0].name = "main";
      checked.phases[0].controller = spec.controller;
    }
    // external phases are not certified (skipped below), so they are allowed here
    if (Diagnostics v = validate(checked, ValidateOptions{.external_controllers = true}); !v.ok()) throw InputError(v);
  }
  Diagnostics d;
  const PlantSpec& plant = spec.plant;
  const int n_channels = plant.dimension == 3 ? 2 : 1;

  std::vector<PhaseSpec> phases = spec.phases;
  std::string prefix = "phases";
  if (phases.empty()) {
    phases.push_back(PhaseSpec{});
    phases[0].name = "scenario controller";
    phases[0].controller = spec.controller;
    prefix = "";
    if (notes) notes->push_back("no phases: the scenario-level controller is checked as one phase");
  }
  auto note = [&](const std::string& s) {
    if (notes) notes->push_back(s);
  };

  const double w = spec.sensors.angle_network.width;
  bool width_checked = false, segments_checked = false;
  std::vector<double> ends;
  std::vector<CertificateTarget> out;
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const PhaseSpec& ph = phases[i];
    const ControllerSpec& c = ph.controller;
    const std::string name = ph.name.empty() ? "phase " + std::to_string(i) : ph.name;
    const std::string path = prefix.empty() ? "controller" : prefix + "[" + std::to_string(i) + "].controller";
    if (c.kind == ControllerKind::kNone || c.kind == ControllerKind::kExternal) {
      note("phase " + std::to_string(i) + " (" + name + "): no theorem1/theorem2 controller, not checked");
      continue;
    }
    // the law's sensors must see the free interval [s_a, s_b] (the same rule as validate(); sensing_domain.hpp)
    const int K = static_cast<int>(plant.segments.size());
    const bool lock_ok = std::all_of(ph.locked.begin(), ph.locked.end(), [K](int k) { return k >= 1 && k <= K; });
    if (lock_ok && K > 0 && std::is_sorted(plant.segments.begin(), plant.segments.end()))
      check_phase_sensing(d, spec, ph, path);
    double l = plant.length;
    if (c.kind == ControllerKind::kTheorem1 && !width_checked) {
      need(d, "sensors.angle_network.width", w, true);
      width_checked = true;
    }
    if (c.kind == ControllerKind::kTheorem2) {
      if (!segments_checked) {
        need(d, "plant.length", plant.length, true);
        ends = segment_ends(plant, d);
        segments_checked = true;
      }
      l = moving_length(ends, ph.locked, prefix.empty() ? "locked" : prefix + "[" + std::to_string(i) + "].locked", d);
      if (!(l > 0.0)) {
        note("phase " + std::to_string(i) + " (" + name + "): every segment is locked, not checked");
        continue;
      }
    }
    need(d, path + ".M", c.M, false);
    for (int ch = 0; ch < n_channels; ++ch) {
      const auto k = static_cast<std::size_t>(ch);
      need(d, path + ".k1[" + std::to_string(ch) + "]", c.k1[k], false);
      need(d, path + ".k2[" + std::to_string(ch) + "]", c.k2[k], false);
      const ChannelParams& p = ch == 0 ? plant.theta : plant.q;
      CertificateTarget t;
      t.phase_index = i;
      t.phase_name = name;
      t.channel = ch;
      t.controller = c.kind;
      t.sensor_width = w;
      t.inputs = {p.I_rho, p.EI, p.b, p.c, plant.c_sign, w > 0.0 ? std::numbers::pi * std::numbers::pi / (w * w) : 0.0,
                  l, c.k1[k], c.k2[k], c.M};
      if (c.kind == ControllerKind::kTheorem2 && !(w > 0.0)) t.inputs.Lambda = 1.0;  // unused by Theorem 2
      out.push_back(t);
    }
  }
  if (!d.ok()) throw InputError(d);
  return out;
}

bool CheckGainsResult::corrected_hold() const {
  return std::all_of(checks.begin(), checks.end(), [](const ChannelCheck& c) { return c.corrected.holds(); });
}

CheckGainsResult check_gains(const ScenarioSpec& spec, std::optional<double> synth_gamma, bool suggest) {
  if (synth_gamma && (!(*synth_gamma > 0.0) || !std::isfinite(*synth_gamma))) {
    throw std::invalid_argument("check_gains: expected a synthesis gamma > 0 and finite, got " +
                                format_number(*synth_gamma));
  }
  CheckGainsResult r;
  r.scenario = spec.name;
  r.synth_gamma = synth_gamma;
  for (const CertificateTarget& t : certificate_targets(spec, &r.notes)) {
    const bool t1 = t.controller == ControllerKind::kTheorem1;
    const CertificateVariant printed = t1 ? CertificateVariant::kTheorem1Printed : CertificateVariant::kTheorem2Printed;
    const CertificateVariant corrected = t1 ? CertificateVariant::kTheorem1Corrected : CertificateVariant::kTheorem2Corrected;
    ChannelCheck c{t, certify(printed, t.inputs, r.grid), certify(corrected, t.inputs, r.grid),
                   reduced_poles(t1 ? 1 : 2, t.inputs), std::nullopt, std::nullopt};
    if (synth_gamma) c.synthesis = synthesize_gains(corrected, t.inputs, *synth_gamma);
    if (suggest && !c.corrected.holds()) c.suggestion = synthesize_gains(corrected, t.inputs, kSuggestionGamma);
    r.checks.push_back(std::move(c));
  }
  return r;
}

}  // namespace tentacle
