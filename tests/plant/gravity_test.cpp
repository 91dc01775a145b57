// The gravity term h(w) of (3.1) by the rotation recurrence (distributed_gravity.cpp) against cos/sin per
// node and the trapezoid rule written out here, for node steps in every Taylor-degree range and beyond
// (the libm fallback), planar and 3-D, paper and physical models.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tentacle/plant/distributed_plant.hpp"

namespace tentacle {
namespace {

// h by the definitions of distributed_plant.hpp, cos/sin per node
std::array<Eigen::VectorXd, 2> direct(const DistributedModel& m, const std::array<Eigen::VectorXd, 2>& w) {
  const auto& p = m.spec;
  const int n = m.n_nodes;
  std::array<Eigen::VectorXd, 2> h{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  double acc_t = 0.0, acc_q = 0.0;
  for (int i = 0; i < n; ++i) {
    const double ft = std::cos(w[0](i)) * std::sin(w[1](i)), fq = std::sin(w[0](i)) * std::cos(w[1](i));
    if (p.gravity == GravityModel::kPaper) {
      if (i > 0) {
        acc_t += 0.5 * m.ds * (std::cos(w[0](i - 1)) * std::sin(w[1](i - 1)) + ft);
        acc_q += 0.5 * m.ds * (std::sin(w[0](i - 1)) * std::cos(w[1](i - 1)) + fq);
      }
      h[0](i) = p.rho_b * p.g * p.area * acc_t;
      h[1](i) = p.rho_b * p.g * p.area * acc_q;
    } else {
      h[0](i) = -p.rho_b * p.g * (p.length - m.s(i)) * ft;
      h[1](i) = -p.rho_b * p.g * (p.length - m.s(i)) * fq;
    }
  }
  if (m.n_channels == 1) h[1].setZero();
  return h;
}

TEST(DistributedGravity, RecurrenceMatchesCosinePerNodeToRoundOff) {
  // node steps kappa ds: 0.02 (degree 6), 0.07 (8), 0.15 (10), 0.3 (12), 0.6 (libm), plus a wiggle
  for (int dim : {2, 3})
    for (GravityModel g : {GravityModel::kPaper, GravityModel::kPhysical})
      for (double step : {0.02, 0.07, 0.15, 0.3, 0.6}) {
        PlantSpec p;
        p.dimension = dim;
        p.gravity = g;
        const DistributedModel m = compile_distributed(p, IntegratorSpec{}, {{}});
        DistributedData d = make_distributed_data(m);
        for (int i = 0; i < m.n_nodes; ++i) {
          d.w[0](i) = std::numbers::pi / 2 - step * i + 0.3 * step * std::sin(0.7 * i);
          if (dim == 3) d.w[1](i) = std::numbers::pi / 2 + 0.5 * step * i;
        }
        compute_gravity(m, d);
        const auto ref = direct(m, d.w);
        // |h| <= rho_b g l (physical), rho_b g A l (paper)
        const double scale = p.rho_b * p.g * p.length * (g == GravityModel::kPaper ? p.area : 1.0);
        for (int ch = 0; ch < 2; ++ch)
          EXPECT_LT((d.h[ch] - ref[ch]).cwiseAbs().maxCoeff(), 2e-14 * scale)
              << "dim " << dim << " model " << static_cast<int>(g) << " step " << step << " ch " << ch;
      }
}

TEST(DistributedGravity, NonFiniteAnglesGiveNonFiniteGravity) {
  PlantSpec p;
  const DistributedModel m = compile_distributed(p, IntegratorSpec{}, {{}});
  DistributedData d = make_distributed_data(m);
  d.w[0](40) = std::numeric_limits<double>::quiet_NaN();
  compute_gravity(m, d);
  EXPECT_TRUE(std::isnan(d.h[0](m.n_nodes - 1)));
}

}  // namespace
}  // namespace tentacle
