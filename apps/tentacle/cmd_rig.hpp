#pragma once
// tentacle rig serve / rig control (docs/rig.md).
#include <string>
#include <vector>

namespace tentacle::cli {

struct RigServeArgs {
  std::string scenario, out_dir, faults;
  std::vector<std::string> sets;
  int port = 5005;
  bool lockstep = false, force = false;
  double rate = 0.0, wait = 60.0;
};
/// The simulated rig; exit 0 when its run finished, 1 when not, 2 on bad input (every problem named).
int rig_serve_command(const RigServeArgs& a);

struct RigControlArgs {
  std::string scenario, out_dir, link;
  std::vector<std::string> sets;
  bool force = false, no_realtime = false;
  double rate = 0.0, wait = 10.0;
};
/// The control runtime; exit 0 when every instant was commanded without the safe state, 1 otherwise, 2 on bad input.
int rig_control_command(const RigControlArgs& a);

}  // namespace tentacle::cli
