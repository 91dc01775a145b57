// Energy and unconstrained forward dynamics of the chain (for tests and the integration layer).
#include <stdexcept>
#include <string>

#include "internal.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

namespace tentacle {
namespace ci = chain_internal;

namespace {
void check_size(const char* what, Eigen::Index got, int expected) {
  if (got != expected)
    throw std::invalid_argument(std::string(what) + ": expected size " + std::to_string(expected) + ", got " + std::to_string(got));
}
}  // namespace

ChainEnergy chain_energy(const ChainModel& m, ChainData& d) {
  ChainEnergy e;
  auto& w = d.work;
  ci::with_space(m, [&](auto s) {
    using S = decltype(s);
    ci::aba_kinematics<S>(m, w, d.q, d.v);
    auto A = ci::arrays(m, w, S{});
    for (int k = 0; k < m.n_dof; ++k) e.kinetic += 0.5 * A.v[k].dot(A.I[k] * A.v[k]);
  });
  const int n = m.dofs_per_joint;
  for (int k = n - 1; k < m.n_dof; k += n) {
    const Eigen::Vector3d com = w.p[k] + w.R[k].col(2) * (0.5 * m.spacing);
    e.gravity -= m.vertebra_mass * m.gravity_base.dot(com);
  }
  const int last = m.n_dof - 1;
  e.gravity -= m.spec.tip_mass * m.gravity_base.dot(w.p[last] + w.R[last].col(2) * m.spacing);
  for (std::size_t i = 0; i < m.load_force.size(); ++i) {  // constant forces: V = -F . x
    const int k = static_cast<int>(i) * n + n - 1;
    e.gravity -= m.load_force[i].dot(w.p[k]) + w.R[k].col(2).dot(m.load_lever[i]);
  }
  e.elastic = 0.5 * (m.stiffness.array() * d.q.array().square()).sum();
  return e;
}

Eigen::VectorXd chain_forward_dynamics(const ChainModel& m, ChainData& d, const Eigen::VectorXd& q,
                                       const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
  check_size("chain_forward_dynamics q", q.size(), m.n_dof);
  check_size("chain_forward_dynamics v", v.size(), m.n_dof);
  check_size("chain_forward_dynamics tau", tau.size(), m.n_dof);
  auto& w = d.work;
  std::fill(w.mode.begin(), w.mode.end(), 0);
  w.armature.setZero();
  Eigen::VectorXd qdd = Eigen::VectorXd::Zero(m.n_dof);
  ci::with_space(m, [&](auto s) {
    using S = decltype(s);
    ci::aba_kinematics<S>(m, w, q, v);
    ci::aba_solve<S>(m, w, tau, w.armature, w.mode, qdd, w.lambda);
  });
  return qdd;
}

}  // namespace tentacle
