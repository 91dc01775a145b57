#pragma once
/// \file run_meta.hpp
/// The viewer's description of a run ("meta", docs/viewer_protocol.md): what to draw besides the backbone, taken
/// from the resolved scenario, with what the run's files add (status, series names, frame counts).
///
///   {"name", "plant": "distributed"|"chain", "dimension", "length", "radius" (the tube's display radius, m: the
///    chain's vertebra radius, else length / 60), "segments": [s_1..s_K], "phases": [{"name", "t_start", "t_end",
///    "locked": [1-based segment indices], "controller": "none"|"theorem1"|..., "target": {...}}], "t_end",
///    "status", "message", "sensors": {"positions": [..] (angle network, [] when disabled), "width", "tip_length"},
///    "films": [{"segment": k (1-based), "s0", "s1"}] (chain), "world": {"cylinder": {"radius"}|null,
///    "objects": [{"kind": "plane"|"sphere"|"cylinder", "name" (object<i> when unnamed), "point", "normal", "axis",
///    "radius", "length", "contact", "friction"}] (world.objects), "arm_radius": [per segment] ([]: "radius")},
///    "base_pose": {"position", "rotation"} (plant.base_pose; positions are in the world frame), "angles_frame":
///    "base" (distributed: turn the angles' frames by base_pose.rotation) | "world" (chain: chain_data.hpp),
///    "tendons": bool, "pressures": bool, "target": the first phase's target, "series": [timeseries columns],
///    "frames": {"count": F, "points": P}, "dt", "snapshot_every"}

#include <string>
#include <vector>

#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::view {

/// What the run adds to the scenario's description.
struct RunFacts {
  std::string status = "running";  ///< summary.json status ("running" for a live run not yet finished)
  std::string message;
  double t_end = 0.0;              ///< the time reached (live: the scenario's total duration)
  std::vector<std::string> series; ///< timeseries.csv column names, in order
  long long frames = 0;            ///< snapshots (live: 0)
  long long points = 0;            ///< backbone points per snapshot
};

/// The meta JSON text of a run of `spec`.
std::string run_meta_json(const ScenarioSpec& spec, const RunFacts& facts);

}  // namespace tentacle::view
