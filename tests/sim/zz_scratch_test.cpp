#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include "sim_test_util.hpp"
namespace tentacle {
namespace {
using testing::load_repo_scenario;
void acc(const char* file, const char* scheme, double t_from) {
  const Model coarse = compile(load_repo_scenario(file, {std::string("integrator.scheme=") + scheme}));
  const Model fine = compile(load_repo_scenario(file, {"plant.nodes=384", "integrator.dt=1e-4", "integrator.scheme=ars222"}));
  Data dc = make_data(coarse), df = make_data(fine);
  double worst = 0, wt = 0, fin = 0; int wn = 0;
  const int nc = coarse.plant.n_channels;
  while (true) {
    const RunStatus s = step(coarse, dc);
    if (s != RunStatus::kRunning && s != RunStatus::kFinished) break;
    if (s == RunStatus::kFinished) break;
    for (int k = 0; k < 10; ++k) step(fine, df);
    if (dc.step % 50 == 0 && std::fmod(dc.plant.t + 1e-9, 4.0) >= t_from - 1e-6)
      for (int ch = 0; ch < nc; ++ch)
      for (int i = 0; i <= 96; ++i) {
        const double e = std::abs(dc.plant.w[ch](i) - df.plant.w[ch](4 * i));
        if (e > worst) { worst = e; wt = dc.plant.t; wn = i + 1000 * ch; }
      }
  }
  for (int ch = 0; ch < nc; ++ch) for (int i = 0; i <= 96; ++i) fin = std::max(fin, std::abs(dc.plant.w[ch](i) - df.plant.w[ch](4 * i)));
  std::printf("ACC %s %s worst %.3g at t=%.3f node %d final %.3g\n", file, scheme, worst, wt, wn, fin);
}
TEST(Scratch, Acc) {
  for (const char* f : {"scenarios/paper/seq1.yaml", "scenarios/paper/seq2.yaml", "scenarios/paper/problem_b_coil.yaml"})
    for (const char* s : {"ars222", "sbdf2"}) acc(f, s, 0.2);
}
}  // namespace
}  // namespace tentacle
