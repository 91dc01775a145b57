// Cost of contact on the vertebra chain (issue 13; docs/contact.md): one chain_step of 1 ms at N = 24 with 0, 10 and
// 24 vertebrae in contact with a table, against the same chain without objects.
//   build/bench/contact_benchmark --benchmark_counters_tabular=true
// The arm lies along world +X (base turned about Y), gravity presses it onto a plane at z = -0.02 m; the first
// segment's arm radius decides how many vertebrae are within the contact margin (0.005 m: the proximal 14 are 1.5 cm
// clear, only the distal 10 are in contact; 0.02 m: all 24). The contact count per step is reported as a counter.
// A tip couple alternating every 0.5 s keeps the arm sliding on the table (friction mu = 0.3).
#include <benchmark/benchmark.h>

#include <numbers>

#include <Eigen/Geometry>

#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

ChainModel contact_model(int dim, int contacts) {
  ChainSpec s;
  s.links = 24;
  s.gap = 0.36 / 24;
  s.actuator = ChainActuator::kTipCouple;
  ChainGeometry g;
  g.dimension = dim;
  g.segments = {14.0 / 24.0, 1.0};
  g.base_rotation = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  if (contacts > 0) {
    ContactObject table;
    table.kind = ContactObject::Kind::kPlane;
    table.point = Eigen::Vector3d(0, 0, -0.02);
    table.friction = 0.3;
    g.objects.push_back(table);
    g.arm_radius = {contacts == 24 ? 0.02 : 0.005, 0.02};
  }
  return compile_chain(s, g);
}

void BM_ChainContactStep(benchmark::State& state) {
  const int dim = static_cast<int>(state.range(0)), wanted = static_cast<int>(state.range(1));
  const ChainModel m = contact_model(dim, wanted);
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  u.torque = {0.05, 0.02};
  for (int i = 0; i < 300; ++i) chain_step(m, d, 1e-3, u);  // settle onto the table
  long steps = 0, contacts = 0, iterations = 0, sweeps = 0;
  for (auto _ : state) {
    u.torque[0] = (steps / 500) % 2 ? 0.05 : -0.05;
    benchmark::DoNotOptimize(chain_step(m, d, 1e-3, u));
    contacts += d.stats.contacts;
    iterations += d.stats.iterations;
    sweeps += d.stats.contact_sweeps;
    ++steps;
  }
  state.counters["contacts"] = static_cast<double>(contacts) / static_cast<double>(steps);
  state.counters["iters/step"] = static_cast<double>(iterations) / static_cast<double>(steps);
  state.counters["sweeps/step"] = static_cast<double>(sweeps) / static_cast<double>(steps);
}

}  // namespace

BENCHMARK(BM_ChainContactStep)->ArgsProduct({{2, 3}, {0, 10, 24}});
BENCHMARK_MAIN();
