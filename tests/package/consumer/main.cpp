// Runs the embedded default scenario for 0.1 s through the installed library and prints the tip height.
#include <cstdio>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/simulation.hpp"

int main() {
  tentacle::Diagnostics diags;
  tentacle::ScenarioSpec spec = tentacle::parse_scenario(tentacle::default_scenario_yaml(),
                                                         {"phases[0].duration=0.1", "output.snapshots=[]"}, diags);
  if (!diags.ok()) return 2;
  const tentacle::Model m = tentacle::compile(spec);
  tentacle::Data d = tentacle::make_data(m);
  while (tentacle::step(m, d) == tentacle::RunStatus::kRunning) {
  }
  std::printf("status %s, t = %g s\n", tentacle::to_string(d.status), tentacle::time_of(d));
  return d.status == tentacle::RunStatus::kFinished ? 0 : 1;
}
