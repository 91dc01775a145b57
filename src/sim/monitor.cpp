#include "tentacle/sim/monitor.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include "tentacle/kinematics/backbone.hpp"
#include "tentacle/plant/chain/chain_step.hpp"

namespace tentacle {

namespace {
constexpr const char* kCh[2] = {"theta", "q"};
}  // namespace

namespace {
ChainData d_template(const Model& m) { return make_chain_data(m.chain); }
}  // namespace

Monitor::Monitor(const Model& m) {
  n_sensors_ = m.n_sensors;
  n_channels_ = m.plant.n_channels;
  network_ = m.has_network;
  tip_ = m.has_tip;
  for (const auto& p : m.phases) {
    any_t1_ |= p.spec.controller.kind == ControllerKind::kTheorem1;
    any_t2_ |= p.spec.controller.kind == ControllerKind::kTheorem2;
  }
  names_ = {"t", "phase", "tau_theta", "tau_q", "tip_x", "tip_y", "tip_z", "kappa_tip_theta", "kappa_tip_q",
            "theta_tip", "q_tip", "energy"};
  auto per_ch = [&](const std::string& base) {
    for (int ch = 0; ch < n_channels_; ++ch) names_.push_back(base + "_" + kCh[ch]);
  };
  chain_ = m.is_chain;
  if (chain_) {
    per_ch("tau_cmd");
    per_ch("current");
    for (int f = 0; f < m.n_films; ++f)
      for (const char* c : {"_kappa", "_kappa_rate", "_true", "_counts"}) names_.push_back("film" + std::to_string(f) + c);
    for (int k = 0; k < m.chain.n_segments; ++k) names_.push_back("pressure" + std::to_string(k));
    names_.push_back("stick_dofs");
    // contact (docs/contact.md): per contact object its grasp force and contact length, then per vertebra
    for (std::size_t i = 0; i < m.spec.world.objects.size(); ++i) {
      const WorldObjectSpec& o = m.spec.world.objects[i];
      if (!o.contact) continue;
      const std::string base = "contact_" + (o.name.empty() ? "object" + std::to_string(i) : o.name);
      names_.push_back(base + "_force");
      names_.push_back(base + "_length");
      for (int v = 0; v < m.chain.n_links; ++v) names_.push_back(base + "_fn" + std::to_string(v));
      for (int v = 0; v < m.chain.n_links; ++v) names_.push_back(base + "_ft" + std::to_string(v));
    }
    scratch_chain_ = d_template(m);
  }
  if (network_) {
    per_ch("wsv");
    per_ch("wsv_rate");
    for (const char* base : {"y", "yrate", "what"})
      for (int i = 0; i < n_sensors_; ++i) per_ch(base + std::to_string(i));
    per_ch("kappa_hat");
  }
  if (any_t1_) {
    per_ch("wsv_err");
    per_ch("wsv_err_rate");
  }
  if (tip_) {
    per_ch("kappa_m");
    per_ch("kappa_m_rate");
  }
  if (any_t2_) {
    per_ch("kappa_err");
    per_ch("kappa_err_rate");
  }
  if (any_t1_ || any_t2_) {
    per_ch("eta");
    per_ch("J");
    names_.push_back("V");
  }
  if (n_channels_ > 1) names_.push_back("singular");  // 3-D: 1 where some sample has sin q = 0 (spec §2)
  r_.resize(m.plant.n_nodes, 3);
  d1_.resize(m.plant.n_nodes);
  scratch_.w = {Eigen::VectorXd::Zero(m.plant.n_nodes), Eigen::VectorXd::Zero(m.plant.n_nodes)};
  scratch_.h = scratch_.w;
}

void Monitor::evaluate(const Model& m, const Data& d, std::vector<double>& row, std::vector<char>& present) {
  const auto& P = m.plant;
  const PhaseModel& ph = m.phases[std::max(d.phase, 0)];
  const PhaseDesign* des = d.designs.empty() ? nullptr : &d.designs.back();
  const int N = P.n_nodes - 1;
  row.assign(names_.size(), 0.0);
  present.assign(names_.size(), 1);
  std::size_t k = 0;
  auto put = [&](double v) { row[k++] = v; };
  auto skip = [&]() { present[k] = 0; row[k++] = 0.0; };
  put(d.t);
  put(d.phase);
  const Channels tau = applied_torque(m, d);
  put(tau[0]);
  put(tau[1]);
  if (chain_) {
    // the chain: tip joint, last joint's bend over one spacing, energy of the multibody model
    const int L = m.chain.n_links;
    const Eigen::Vector3d& tip = d.chain.joint_positions.back();
    put(tip.x());
    put(tip.y());
    put(tip.z());
    for (int ch = 0; ch < 2; ++ch) put((d.chain_w[ch](L - 1) - d.chain_w[ch](L - 2)) / m.chain.spacing);
    put(d.chain_w[0](L - 1));
    put(d.chain_w[1](L - 1));
    scratch_chain_ = d.chain;  // chain_energy needs a workspace; same sizes: no allocation after the first copy
    put(chain_energy(m.chain, scratch_chain_).total());
  } else {
    kinematics::backbone(P.s, d.plant.w[0], d.plant.w[1], kinematics::Vec3::Zero(), r_);  // q = pi/2 when planar
    kinematics::to_world(P.base_rotation, P.base_position, r_);  // plant.base_pose (identity: untouched)
    put(r_(N, 0));
    put(r_(N, 1));
    put(r_(N, 2));
    for (int ch = 0; ch < 2; ++ch) {
      const auto& w = d.plant.w[ch];
      put((3.0 * w(N) - 4.0 * w(N - 1) + w(N - 2)) / (2.0 * P.ds));
    }
    put(d.plant.w[0](N));
    put(d.plant.w[1](N));
    put(energy(P, d.plant, d.plant.tau));
  }
  if (chain_) {
    for (int ch = 0; ch < n_channels_; ++ch) put(d.plant.tau[ch]);
    for (int ch = 0; ch < n_channels_; ++ch) put(d.chain.current[ch]);
    for (int f = 0; f < m.n_films; ++f) {
      const auto& film = d.chain.films[static_cast<std::size_t>(f)];
      put(d.readings.film_kappa[f]);
      put(d.readings.film_kappa_rate[f]);
      put(film.curvature);
      put(static_cast<double>(film.counts));
    }
    for (int seg = 0; seg < m.chain.n_segments; ++seg) put(d.chain.pressure[static_cast<std::size_t>(seg)]);
    put(d.chain.stats.stick_dofs);
    const int no = m.chain.n_objects, nl = m.chain.n_links;
    for (int o = 0; o < no; ++o) {
      double force = 0.0, length = 0.0;
      for (int v = 0; v < nl; ++v) {
        const ContactSample& c = d.chain.contacts[static_cast<std::size_t>(v * no + o)];
        force += c.normal;
        if (c.normal > 0.0) length += m.chain.spacing;
      }
      put(force);
      put(length);
      for (int v = 0; v < nl; ++v) put(d.chain.contacts[static_cast<std::size_t>(v * no + o)].normal);
      for (int v = 0; v < nl; ++v) put(d.chain.contacts[static_cast<std::size_t>(v * no + o)].tangential);
    }
  }
  // angle network
  Channels wsv{0, 0}, wsv_rate{0, 0}, kappa_hat{0, 0};
  if (network_) {
    for (int ch = 0; ch < n_channels_; ++ch) {
      wsv[ch] = ph.network.wsv.dot(sample_angles(m, d, ch));
      wsv_rate[ch] = ph.network.wsv.dot(sample_rates(m, d, ch));
    }
    for (int ch = 0; ch < n_channels_; ++ch) put(wsv[ch]);
    for (int ch = 0; ch < n_channels_; ++ch) put(wsv_rate[ch]);
    for (int i = 0; i < n_sensors_; ++i)
      for (int ch = 0; ch < n_channels_; ++ch) put(d.readings.y[ch](i));
    for (int i = 0; i < n_sensors_; ++i)
      for (int ch = 0; ch < n_channels_; ++ch) put(d.readings.y_rate[ch](i));
    int first = -1, last = -1;
    for (int i = 0; i < n_sensors_; ++i) {
      const double ci = ph.network.chi_int[i];
      if (ci > 0) {
        if (first < 0) first = i;
        last = i;
      }
      for (int ch = 0; ch < n_channels_; ++ch) ci > 0 ? put(d.readings.y[ch](i) / ci) : skip();
    }
    for (int ch = 0; ch < n_channels_; ++ch) {
      if (first >= 0 && last > first) {
        const double a = d.readings.y[ch](first) / ph.network.chi_int[first];
        const double b = d.readings.y[ch](last) / ph.network.chi_int[last];
        kappa_hat[ch] = (b - a) / (ph.network.positions[last] - ph.network.positions[first]);
        put(kappa_hat[ch]);
      } else {
        skip();
      }
    }
  }
  const bool t1 = des && des->kind == ControllerKind::kTheorem1 && des->t1.ok;
  const bool t2 = des && des->kind == ControllerKind::kTheorem2 && des->t2.ok;
  Channels x{0, 0}, xd{0, 0};  // Lyapunov coordinates per channel
  if (any_t1_)
    for (int part = 0; part < 2; ++part)
      for (int ch = 0; ch < n_channels_; ++ch) {
        if (!t1) {
          skip();
          continue;
        }
        x[ch] = des->t1.gains.wsv_d[ch] - wsv[ch];
        xd[ch] = -wsv_rate[ch];
        put(part == 0 ? x[ch] : xd[ch]);
      }
  if (tip_) {
    for (int ch = 0; ch < n_channels_; ++ch) put(d.readings.kappa_m[ch]);
    for (int ch = 0; ch < n_channels_; ++ch) put(d.readings.kappa_m_rate[ch]);
  }
  if (any_t2_)
    for (int part = 0; part < 2; ++part)
      for (int ch = 0; ch < n_channels_; ++ch) {
        if (!t2) {
          skip();
          continue;
        }
        const int src = des->t2.gains.source;
        const double km = src > 0 ? d.readings.film_kappa[src - 1] : d.readings.kappa_m[ch];
        const double kr = src > 0 ? d.readings.film_kappa_rate[src - 1] : d.readings.kappa_m_rate[ch];
        if (part == 0) x[ch] = des->t2.gains.kappa_d[ch] - km, put(x[ch]);
        else xd[ch] = -kr, put(xd[ch]);
      }
  if (any_t1_ || any_t2_) {
    // eta (3.39) and the diagonal shape Jacobian (A1.2), d h~ / d omega~ by a uniform shift
    const PlantLayout& lay = P.layouts[d.plant.layout];
    const double la = lay.all_locked ? 0.0 : P.spec.length - (lay.neumann_left ? 0.0 : P.s(lay.first_free - 1));
    Channels dh{0, 0};
    if (P.spec.gravity != GravityModel::kOff && (t1 || t2) && !chain_) {
      const double delta = 1e-6;
      scratch_.layout = d.plant.layout;
      scratch_.w = d.plant.w;
      compute_gravity(P, scratch_);
      Channels h0{0, 0};
      for (int ch = 0; ch < n_channels_; ++ch) h0[ch] = t1 ? ph.network.wsv.dot(scratch_.h[ch]) : scratch_.h[ch].mean();
      for (int ch = 0; ch < n_channels_; ++ch) {
        scratch_.w = d.plant.w;
        scratch_.w[ch].array() += delta;
        compute_gravity(P, scratch_);
        const double h1 = t1 ? ph.network.wsv.dot(scratch_.h[ch]) : scratch_.h[ch].mean();
        dh[ch] = (h1 - h0[ch]) / delta;
      }
    }
    for (int part = 0; part < 2; ++part)
      for (int ch = 0; ch < n_channels_; ++ch) {
        if (!t1 && !t2) {
          skip();
          continue;
        }
        const double err = t1 ? kappa_hat[ch] - des->t1.kappa_target[ch] : -x[ch];
        if (part == 0) put(0.5 * err * err);
        else put(-err * la / P.params[ch].EI * (P.sigma_c * P.params[ch].c + dh[ch]));
      }
    if (t1 || t2) {
      double V = 0.0;
      for (int ch = 0; ch < n_channels_; ++ch) {
        const auto& cp = P.params[ch];
        const double a = des->alpha[ch];
        if (t1) {  // (A2.1) with P (A2.4): 1/2 I x'^2 + a I x x' + 1/2 S x^2
          const double S = cp.EI * ph.network.Lambda - P.sigma_c * cp.c;
          V += 0.5 * cp.I_rho * xd[ch] * xd[ch] + a * cp.I_rho * x[ch] * xd[ch] + 0.5 * S * x[ch] * x[ch];
        } else {  // spec §7.4 on e = Delta kappa / l_a: P = [[m, a m], [a m, k_c]]
          const double mm = 0.5 * la * la * cp.I_rho, kc = des->t2.gains.K1[ch] - 0.5 * P.sigma_c * la * la * cp.c;
          const double e = x[ch] / la, ed = xd[ch] / la;
          V += 0.5 * (mm * ed * ed + 2.0 * a * mm * e * ed + kc * e * e);
        }
      }
      put(V);
    } else {
      skip();
    }
  }
  if (n_channels_ > 1) {  // the chart singularity of the angle parametrisation, theta undefined there
    bool singular = m.is_chain && d.chain.stats.singular;
    const Eigen::VectorXd& q = sample_angles(m, d, 1);
    for (Eigen::Index i = 0; i < q.size() && !singular; ++i) singular = kinematics::chart_singular(q(i));
    put(singular ? 1.0 : 0.0);
  }
}

void Monitor::shape(const Model& m, const Data& d, Eigen::Matrix<double, Eigen::Dynamic, 8>& out) {
  const auto& P = m.plant;
  if (chain_) {  // one row per joint j = 0..N: the vertebra above it (the last one at the tip)
    const int L = m.chain.n_links;
    out.resize(L + 1, 8);
    for (int j = 0; j <= L; ++j) {
      const int v = std::min(j, L - 1);
      const Eigen::Vector3d& r = d.chain.joint_positions[static_cast<std::size_t>(j)];
      out(j, 0) = j * m.chain.spacing;
      out(j, 1) = d.chain_w[0](v);
      out(j, 2) = d.chain_w[1](v);
      out.block<1, 3>(j, 3) = r.transpose();
      out(j, 6) = v > 0 ? (d.chain_w[0](v) - d.chain_w[0](v - 1)) / m.chain.spacing : 0.0;
      out(j, 7) = v > 0 ? (d.chain_w[1](v) - d.chain_w[1](v - 1)) / m.chain.spacing : 0.0;
    }
    return;
  }
  out.resize(P.n_nodes, 8);
  kinematics::backbone(P.s, d.plant.w[0], d.plant.w[1], kinematics::Vec3::Zero(), r_);
  kinematics::to_world(P.base_rotation, P.base_position, r_);  // plant.base_pose (identity: untouched)
  out.col(0) = P.s;
  out.col(1) = d.plant.w[0];
  out.col(2) = d.plant.w[1];
  out.col(3) = r_.col(0);
  out.col(4) = r_.col(1);
  out.col(5) = r_.col(2);
  kinematics::derivative(d.plant.w[0], P.ds, d1_);
  out.col(6) = d1_;
  kinematics::derivative(d.plant.w[1], P.ds, d1_);
  out.col(7) = d1_;
}

}  // namespace tentacle
