// The sensing domain [s_a, s_b] of a lock pattern and the sensing rule of a controlled phase (sensing_domain.hpp).
#include "tentacle/sensing/sensing_domain.hpp"

#include <algorithm>
#include <cmath>

namespace tentacle {

namespace {

bool is_locked(const std::vector<int>& locked, int k) {
  return std::find(locked.begin(), locked.end(), k) != locked.end();
}

// the 1-based segment holding s (the first one whose end is >= s)
int segment_of(const std::vector<double>& seg, double s) {
  for (std::size_t k = 0; k < seg.size(); ++k)
    if (s <= seg[k]) return static_cast<int>(k) + 1;
  return static_cast<int>(seg.size());
}

std::string list_of(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

const char* name_of(ControllerKind k) { return k == ControllerKind::kTheorem1 ? "theorem1" : "theorem2"; }

}  // namespace

SensingDomain sensing_domain(const PlantSpec& plant, const std::vector<int>& locked, NetworkDomain domain) {
  const double l = plant.length;
  const std::vector<double>& seg = plant.segments;
  const int K = static_cast<int>(seg.size());
  SensingDomain dom;
  int first = 1, last = K;  // free segments [first, last]
  while (first <= K && is_locked(locked, first)) ++first;
  while (last >= 1 && is_locked(locked, last)) --last;
  if (K == 0 || first > K) {
    dom.begin = dom.end = dom.free_begin = l;
    dom.all_locked = K > 0;
    if (K == 0) dom = SensingDomain{0.0, l, 0.0, false};
    return dom;
  }
  dom.free_begin = first == 1 ? 0.0 : seg[first - 2];
  dom.end = last == K ? l : seg[last - 1];
  dom.begin = domain == NetworkDomain::kWhole ? 0.0 : dom.free_begin;
  return dom;
}

void check_phase_sensing(Diagnostics& d, const ScenarioSpec& spec, const PhaseSpec& phase, const std::string& prefix) {
  const ControllerSpec& c = phase.controller;
  if (c.kind == ControllerKind::kNone || phase.locked.empty()) return;
  const SensingDomain dom = sensing_domain(spec.plant, phase.locked, c.network);
  const std::vector<double>& seg = spec.plant.segments;
  const std::string lk = "locked = " + list_of(phase.locked);
  if (dom.all_locked) {
    d.add(prefix + ".kind", name_of(c.kind),
          "every segment is locked (" + lk + "): nothing moves and every sensor lies on a locked segment, so the law "
          "has no feedback; use controller.kind = none for this phase");
    return;
  }
  if (c.kind == ControllerKind::kTheorem1) {
    const AngleNetworkSpec& a = spec.sensors.angle_network;
    if (!a.enabled || !(a.width > 0) || a.positions.empty()) return;  // the network's own rules report these
    const bool reaches = std::any_of(a.positions.begin(), a.positions.end(), [&](double x) {
      return std::abs(dom.end - x) < a.width / 2 && x + a.width / 2 > dom.begin;
    });
    if (reaches) return;
    std::string on_locked;
    for (std::size_t i = 0; i < a.positions.size(); ++i) {
      const int k = segment_of(seg, a.positions[i]);
      const bool in_free = a.positions[i] >= dom.free_begin && a.positions[i] <= dom.end;
      if (!in_free && is_locked(phase.locked, k))
        on_locked += std::string(on_locked.empty() ? "" : ", ") + "sensors.angle_network.positions[" +
                     std::to_string(i) + "] = " + format_number(a.positions[i]) + " (segment " + std::to_string(k) + ")";
    }
    d.add(prefix + ".kind", "theorem1",
          "no angle-sensor weight reaches s_b = " + format_number(dom.end) + ", the end of the free interval [" +
              format_number(dom.free_begin) + ", " + format_number(dom.end) + "] where the tip couple acts (" + lk +
              "): chi(s_b) = 0 and law (4.2) has no feedback" +
              (on_locked.empty() ? std::string() : "; on locked segments: " + on_locked) +
              " (add a sensor at s_b or lock fewer segments)");
  } else if (c.kind == ControllerKind::kTheorem2) {
    const int K = static_cast<int>(seg.size());
    if (c.film_segment == 0) {
      if (is_locked(phase.locked, K))
        d.add(prefix + ".kind", "theorem2",
              "the tip curvature sensor (at s = " + format_number(spec.plant.length) + ") lies on locked segment " +
                  std::to_string(K) + " (" + lk + "): it reads a rigid part and law (4.5) has no feedback");
    } else if (c.film_segment >= 1 && c.film_segment <= K && is_locked(phase.locked, c.film_segment)) {
      d.add(prefix + ".film_segment", std::to_string(c.film_segment),
            "the thick-film sensor of segment " + std::to_string(c.film_segment) + " lies on a locked segment (" + lk +
                "): law (4.5) has no feedback");
    }
  }
}

}  // namespace tentacle
