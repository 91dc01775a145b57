// Step cost of the vertebra-chain plant against the number of links: O(N) expected.
//   build/bench/chain_benchmark --benchmark_counters_tabular=true
// BM_ChainStep: one chain_step of 1 ms (default integrator: midpoint, one substep, fixed-point
// iterations of the hybrid ABA), hinge chain (2-D) or universal joints (3-D), gravity, a tip couple
// that keeps the arm moving. BM_ChainAba: one articulated-body pass (chain_forward_dynamics).
#include <benchmark/benchmark.h>

#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

ChainModel bench_model(int links, int dim) {
  ChainSpec s;
  s.links = links;
  s.gap = 0.36 / links;  // the rig's gap / spacing ratio
  s.actuator = ChainActuator::kTipCouple;
  ChainGeometry g;
  g.dimension = dim;
  g.segments = {1.0};
  return compile_chain(s, g);
}

void BM_ChainStep(benchmark::State& state) {
  const ChainModel m = bench_model(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  u.torque = {1.0, 0.3};
  for (int i = 0; i < 200; ++i) chain_step(m, d, 1e-3, u);  // warm up into a moving state
  long iterations = 0, steps = 0;
  for (auto _ : state) {
    u.torque[0] = (steps / 500) % 2 ? 1.0 : -1.0;  // keep it moving
    benchmark::DoNotOptimize(chain_step(m, d, 1e-3, u));
    iterations += d.stats.iterations;
    ++steps;
  }
  state.counters["iters/step"] = static_cast<double>(iterations) / static_cast<double>(steps);
  state.counters["us/link"] = benchmark::Counter(static_cast<double>(steps) * static_cast<double>(m.n_links),
                                                 benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                                                 benchmark::Counter::kIs1000);
  state.SetComplexityN(state.range(0));
}

void BM_ChainAba(benchmark::State& state) {
  const ChainModel m = bench_model(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  ChainData d = make_chain_data(m);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(m.n_dof, 0.02), v = Eigen::VectorXd::Constant(m.n_dof, 0.1),
                        tau = Eigen::VectorXd::Zero(m.n_dof);
  for (auto _ : state) benchmark::DoNotOptimize(chain_forward_dynamics(m, d, q, v, tau));
  state.SetComplexityN(state.range(0));
}

}  // namespace

BENCHMARK(BM_ChainStep)->ArgsProduct({{24, 100, 200}, {2}})->Complexity(benchmark::oN);
BENCHMARK(BM_ChainStep)->ArgsProduct({{24, 100, 200}, {3}})->Complexity(benchmark::oN);
BENCHMARK(BM_ChainAba)->ArgsProduct({{24, 100, 200}, {2}})->Complexity(benchmark::oN);
BENCHMARK(BM_ChainAba)->ArgsProduct({{24, 100, 200}, {3}})->Complexity(benchmark::oN);
BENCHMARK_MAIN();
