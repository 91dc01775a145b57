// The C++ API in one file (docs/library.md): compile a scenario, run it with the built-in law, then with your own
// controller on the same readings and limits, and move the state around.
//   build against the installed package: find_package(tentacle) + target_link_libraries(... tentacle::io)
#include <cstdio>
#include <vector>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/sim/simulation.hpp"

using namespace tentacle;

// A user law: a PD on the mean of the angle-network readings (readings in, torque out; no allocation).
class MeanPd final : public Controller {
 public:
  MeanPd(double target, double kp, double kd) : target_(target), kp_(kp), kd_(kd) {}
  void compute(const Readings& r, Channels& tau) override {
    const double y = r.y[0].mean(), y_rate = r.y_rate[0].mean();
    tau = {kp_ * (target_ - y) - kd_ * y_rate, 0.0};
  }
  bool linear_law(LinearLaw&) const override { return false; }
  [[nodiscard]] std::string_view name() const override { return "mean_pd"; }

 private:
  double target_, kp_, kd_;
};

int main() {
  const char* yaml = R"yaml(name: library_example
integrator: {dt: 1.0e-4}
controller: {kind: theorem1, timing: sampled, rate_hz: 10000, torque_limit: 1.0}
phases: [{name: bend, duration: 0.5}]
)yaml";
  Diagnostics diags;
  ScenarioSpec spec = parse_scenario(yaml, {}, diags);
  if (!diags.ok()) {
    std::fprintf(stderr, "%s", diags.to_string().c_str());
    return 2;
  }
  // 1. the built-in Theorem 1 law
  const Model model = compile(spec);  // validates; throws InputError
  Data data = make_data(model);        // allocates once; designs phase 0
  std::printf("ZOH spectral radius of the sampled loop: %.6f\n", data.designs[0].zoh_spectral_radius);
  while (step(model, data) == RunStatus::kRunning) {
  }
  std::printf("theorem1: %s at t = %g s, tip angle %.4f rad\n", to_string(data.status), data.t,
              data.plant.w[0](model.plant.n_nodes - 1));

  // 2. the same phase with your own law (controller.kind = external), same sensors, same limits
  spec.controller.kind = ControllerKind::kExternal;
  for (auto& ph : spec.phases) ph.controller.kind = ControllerKind::kExternal;
  const Model ext_model = compile(spec);
  MeanPd pd(0.05, 2.0, 0.05);
  Data ext = make_data(ext_model, ExternalControllers{&pd});
  std::vector<Data> runs;
  for (int k = 0; k < 1000; ++k) step(ext_model, ext);
  runs.push_back(std::move(ext));  // a Data is movable: the run continues in the vector
  const std::vector<double> x = get_state(ext_model, runs[0]);  // [w, v] per channel
  while (step(ext_model, runs[0]) == RunStatus::kRunning) {
  }
  std::printf("external: %s at t = %g s, tip angle %.4f rad (state size %zu)\n", to_string(runs[0].status),
              runs[0].t, runs[0].plant.w[0](ext_model.plant.n_nodes - 1), x.size());
  // 3. the phase controller alone, as a rig loop would call it: readings in, limited torque out
  const Channels tau = runs[0].control.command(runs[0].readings, runs[0].t);
  std::printf("one more command: %.4f N m (limit %g)\n", tau[0], runs[0].control.limits().torque_limit);
  return runs[0].status == RunStatus::kFinished && data.status == RunStatus::kFinished ? 0 : 1;
}
