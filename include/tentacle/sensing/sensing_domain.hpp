#pragma once
/// \file sensing_domain.hpp
/// The sensing domain of a phase: the free interval [s_a, s_b] of its lock pattern (spec §3.3, §4.1;
/// docs/locking_and_sensing.md).
///
/// The plant integrates one free interval: s_a = 0 at the base, or the end of a locked proximal run; s_b = l at
/// the tip, or the start of a locked distal run, where the tip couple tau acts on the free part (a pure couple
/// passes through the rigid locked suffix: EI w_s(s_b^-) = tau). The angle network of a Theorem 1 law reads
/// y_i = int_{s_a}^{s_b} chi^i w ds, and chi and G = chi_bar / chi(s_b) of (4.2) are taken at s_b, the point
/// where the boundary input acts. NetworkDomain::kWhole keeps the locked proximal sensors (domain [0, s_b]);
/// past s_b nothing is ever sensed into a law (the rigid suffix carries no dynamics of its own).

#include <string>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// [begin, end] of the sensing domain, m. begin == end == l when every segment is locked.
struct SensingDomain {
  double begin = 0.0;  ///< s_a (0 for NetworkDomain::kWhole)
  double end = 0.0;    ///< s_b
  double free_begin = 0.0;  ///< s_a of the free interval (also for kWhole)
  bool all_locked = false;
  [[nodiscard]] double free_length() const { return end - free_begin; }
};

/// The domain of the lock pattern `locked` (1-based segment indices over plant.segments, a proximal run, a
/// distal run or all; indices outside 1..K are ignored) for the network choice `domain`. Never throws.
SensingDomain sensing_domain(const PlantSpec& plant, const std::vector<int>& locked,
                             NetworkDomain domain = NetworkDomain::kActive);

/// The input rule of a controlled phase (spec §4.1): the sensors its law reads must see the free interval.
/// Theorem 1: some angle-network weight must reach s_b (chi(s_b) != 0), otherwise every sensor of the law sits on
/// locked segments (or away from s_b) and law (4.2) is undefined. Theorem 2: the tip curvature sensor (or the
/// thick film of controller.film_segment) must not lie on a locked segment. A controlled phase with every segment
/// locked is an error too (nothing moves, no sensor sees a moving part). Problems are added to d under
/// `prefix` (e.g. "phases[0].controller"), naming the sensors and the segments that hold them. Call only with a
/// valid lock pattern and valid segments.
void check_phase_sensing(Diagnostics& d, const ScenarioSpec& spec, const PhaseSpec& phase, const std::string& prefix);

}  // namespace tentacle
