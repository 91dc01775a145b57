// Step-cost benchmarks of the distributed plant and the Sequence 1 closed loop (Google Benchmark).
// Run: ./build/bench/step_benchmark  (Release build; see README "Benchmarks").
#include <benchmark/benchmark.h>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/plant/distributed_plant.hpp"
#include "tentacle/sim/simulation.hpp"
#include "../src/sim/pipeline.hpp"

using namespace tentacle;

namespace {

ScenarioSpec default_spec() {
  Diagnostics diags;
  ScenarioSpec s = parse_scenario(default_scenario_yaml(), {}, diags);
  if (!diags.ok()) throw std::runtime_error(diags.to_string());
  return s;
}

// one plant step (open loop, constant torque) against N, for each scheme
void plant_step(benchmark::State& state, IntegratorScheme scheme) {
  PlantSpec p;
  p.nodes = static_cast<int>(state.range(0));
  p.segments = {1.0};
  IntegratorSpec integ;
  integ.scheme = scheme;
  integ.dt = scheme == IntegratorScheme::kRk4 ? 1e-4 : 1e-3;
  const DistributedModel m = compile_distributed(p, integ, {{}});
  DistributedData d = make_distributed_data(m);
  BoundaryTorque u;
  u.offset = {-0.05, 0.0};
  for (auto _ : state) {
    step_distributed(m, d, u);
    benchmark::DoNotOptimize(d.w[0].data());
  }
  state.counters["nodes*steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * (p.nodes + 1),
                                                       benchmark::Counter::kIsRate);
}
void BM_PlantStepArs222(benchmark::State& s) { plant_step(s, IntegratorScheme::kArs222); }
void BM_PlantStepSbdf2(benchmark::State& s) { plant_step(s, IntegratorScheme::kSbdf2); }
void BM_PlantStepRk4(benchmark::State& s) { plant_step(s, IntegratorScheme::kRk4); }
BENCHMARK(BM_PlantStepArs222)->RangeMultiplier(2)->Range(24, 1536);
BENCHMARK(BM_PlantStepSbdf2)->RangeMultiplier(2)->Range(24, 1536);
BENCHMARK(BM_PlantStepRk4)->RangeMultiplier(2)->Range(24, 1536);

// the default scenario (Sequence 1, N = 96, dt = 1 ms, continuous Theorem 1 law): 4 simulated seconds
void run_4s(benchmark::State& state, const ScenarioSpec& spec) {
  const Model m = compile(spec);
  for (auto _ : state) {
    Data d = make_data(m);
    while (step(m, d) == RunStatus::kRunning) {
    }
    benchmark::DoNotOptimize(d.plant.w[0].data());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * m.t_end, benchmark::Counter::kIsRate);
}
void BM_DefaultScenario4s(benchmark::State& state) { run_4s(state, default_spec()); }
BENCHMARK(BM_DefaultScenario4s)->Unit(benchmark::kMillisecond);

// the same with each IMEX scheme named explicitly (whatever the default is)
void default_with(benchmark::State& state, IntegratorScheme scheme) {
  ScenarioSpec s = default_spec();
  s.integrator.scheme = scheme;
  run_4s(state, s);
}
void BM_DefaultScenario4sArs222(benchmark::State& s) { default_with(s, IntegratorScheme::kArs222); }
void BM_DefaultScenario4sSbdf2(benchmark::State& s) { default_with(s, IntegratorScheme::kSbdf2); }
BENCHMARK(BM_DefaultScenario4sArs222)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DefaultScenario4sSbdf2)->Unit(benchmark::kMillisecond);

// the same closed loop with a sampled controller at 10 kHz and dt = 0.1 ms (the digital implementation)
void BM_Sequence1Sampled10kHz(benchmark::State& state) {
  ScenarioSpec s = default_spec();
  s.integrator.dt = 1e-4;
  for (auto& ph : s.phases) {
    ph.controller.timing = ControlTiming::kSampled;
    ph.controller.rate_hz = 1e4;
  }
  const Model m = compile(s);
  for (auto _ : state) {
    Data d = make_data(m);
    while (step(m, d) == RunStatus::kRunning) {
    }
    benchmark::DoNotOptimize(d.plant.w[0].data());
  }
}
BENCHMARK(BM_Sequence1Sampled10kHz)->Unit(benchmark::kMillisecond);

// one control period of a rig loop, as the simulation runs it: the real sensing (every sensor's functional, the
// sampling banks, internal::sense) then PhaseController::command (the Theorem 1 law, limits), N = 96, 1 kHz
void BM_ControlStep(benchmark::State& state) {
  ScenarioSpec s = default_spec();
  for (auto& ph : s.phases) {
    ph.controller.timing = ControlTiming::kSampled;
    ph.controller.torque_limit = 0.5;
    ph.controller.torque_rate_limit = 100.0;
  }
  const Model m = compile(s);
  Data d = make_data(m);
  Channels tau{0, 0};
  for (auto _ : state) {
    internal::sense(m, d);
    tau = d.control.command(d.readings, d.t);
    benchmark::DoNotOptimize(tau);
  }
}
BENCHMARK(BM_ControlStep);

}  // namespace

BENCHMARK_MAIN();
