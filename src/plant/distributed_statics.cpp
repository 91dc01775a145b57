#include "tentacle/plant/distributed_statics.hpp"

#include <cmath>

namespace tentacle {

StaticResult solve_static(const DistributedModel& m, int layout, const Channels& tau, std::array<Eigen::VectorXd, 2>& w,
                          int max_iterations, double tolerance) {
  StaticResult res;
  const PlantLayout& lay = m.layouts.at(layout);
  if (lay.all_locked) {
    res.ok = true;
    return res;
  }
  const int n = lay.n_free(), f = lay.first_free;
  // factor A once per channel
  std::array<Tridiagonal, 2> A;
  for (int ch = 0; ch < m.n_channels; ++ch) {
    const ChannelOperator& op = m.ops[layout][ch];
    if (!A[ch].factor(op.a_lower, op.a_diag, op.a_upper)) {
      res.message = "the static operator is singular (e.g. a neumann base with c = 0 has a free rigid rotation)";
      return res;
    }
  }
  DistributedData tmp;  // gravity evaluation needs data arrays (and the layout: a locked suffix's weight)
  tmp.layout = layout;
  tmp.w = w;
  tmp.h = {Eigen::VectorXd::Zero(m.n_nodes), Eigen::VectorXd::Zero(m.n_nodes)};
  std::array<Eigen::VectorXd, 2> ref = w;
  Eigen::VectorXd rhs(n);
  for (int it = 1; it <= max_iterations; ++it) {
    compute_gravity(m, tmp);
    double change = 0.0;
    for (int ch = 0; ch < m.n_channels; ++ch) {
      const ChannelOperator& op = m.ops[layout][ch];
      const double inv = 1.0 / m.params[ch].I_rho;
      // A w = -(source + Dirichlet coupling + tip torque + h / I_rho)
      for (int k = 0; k < n; ++k) rhs(k) = -(op.source + inv * tmp.h[ch](f + k));
      if (!lay.neumann_left) rhs(0) -= op.left_coupling * w[ch](f - 1);
      rhs(n - 1) -= op.tip_gain * tau[ch];
      A[ch].solve_in_place(rhs);
      change = std::max(change, (rhs - tmp.w[ch].segment(f, n)).cwiseAbs().maxCoeff());
      tmp.w[ch].segment(f, n) = rhs;
      for (int i = lay.last_free + 1; i < m.n_nodes; ++i)
        tmp.w[ch](i) = tmp.w[ch](lay.last_free) + ref[ch](i) - ref[ch](lay.last_free);
    }
    res.iterations = it;
    res.residual = change;
    if (!std::isfinite(change)) {
      res.message = "the fixed-point iteration produced a non-finite value";
      return res;
    }
    if ((m.spec.gravity == GravityModel::kOff && m.load_resultant.cols() == 0) || change <= tolerance) {  // loads: iterate too
      res.ok = true;
      w = tmp.w;
      return res;
    }
  }
  res.message = "gravity fixed-point iteration did not converge in " + std::to_string(max_iterations) +
                " iterations (last change " + std::to_string(res.residual) + " rad)";
  return res;
}

}  // namespace tentacle
