// Runtime warnings (sim/warnings.hpp): each kind provoked by a scenario, its count, first time, worst value
// and message checked against the condition evaluated by hand on every state; and none on Sequence 1.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "sim/sim_test_util.hpp"
#include "tentacle/kinematics/backbone.hpp"
#include "tentacle/sim/run.hpp"

namespace tentacle {
namespace {

using testing::load_repo_scenario;

// Counts the states (t = 0 included) at which `cond` holds, with the first time and the largest measure.
struct Counter : RunObserver {
  std::function<bool(const Model&, const Data&, double&)> cond;
  WarningStat stat;
  explicit Counter(std::function<bool(const Model&, const Data&, double&)> c) : cond(std::move(c)) {}
  void look(const Model& m, const Data& d) {
    double v = 0.0;
    if (!cond(m, d, v)) return;
    if (stat.count++ == 0) stat.first_time = d.t, stat.worst = v;
    else stat.worst = std::max(stat.worst, v);
  }
  void on_start(const Model& m, const Data& d) override { look(m, d); }
  void on_step(const Model& m, const Data& d) override { look(m, d); }
};

RunSummary run_with(const ScenarioSpec& spec, Counter* counter) {
  const Model m = compile(spec);
  Data d = make_data(m);
  std::vector<RunObserver*> obs;
  if (counter) obs.push_back(counter);
  return run(m, d, obs);
}

void expect_only(const RunSummary& s, WarningKind kind) {
  for (int k = 0; k < kWarningKinds; ++k) {
    if (static_cast<WarningKind>(k) != kind) {
      EXPECT_EQ(s.warnings.stat[static_cast<std::size_t>(k)].count, 0) << to_string(static_cast<WarningKind>(k));
    }
  }
}

bool starts_with(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

TEST(Warnings, SequenceOneHasNone) {
  const ScenarioSpec spec = load_repo_scenario("scenarios/paper/seq1.yaml");
  const RunSummary s = run_with(spec, nullptr);
  ASSERT_EQ(s.status, RunStatus::kFinished);
  EXPECT_FALSE(s.warnings.any());
  for (int k = 0; k < kWarningKinds; ++k) EXPECT_EQ(s.warnings.stat[static_cast<std::size_t>(k)].count, 0);
}

TEST(Warnings, TorqueSaturationAtTheLimit) {
  // the reproduction: Sequence 1 sampled at 10 kHz with |tau| <= 0.5 N m (the unlimited command is -8.6 N m)
  const ScenarioSpec spec = load_repo_scenario(
      "scenarios/paper/seq1.yaml", {"controller.timing=sampled", "controller.rate_hz=10000", "integrator.dt=1e-4",
                                    "controller.torque_limit=0.5", "phases[0].duration=0.5", "output.snapshots=[]"});
  Counter ref([](const Model&, const Data& d, double& v) {
    v = std::abs(d.tau_cmd[0]);
    return d.control.law() != nullptr && v >= 0.5;
  });
  const RunSummary s = run_with(spec, &ref);
  ASSERT_EQ(s.status, RunStatus::kFinished) << s.message;
  const WarningStat& w = s.warnings[WarningKind::kTorqueSaturation];
  ASSERT_GT(ref.stat.count, 10);
  EXPECT_EQ(w.count, ref.stat.count);
  EXPECT_EQ(w.first_time, ref.stat.first_time);
  EXPECT_LE(w.first_time, 1e-4);  // the first command already saturates
  EXPECT_EQ(w.worst, 0.5);
  EXPECT_EQ(warning_message(WarningKind::kTorqueSaturation, w),
            "torque saturation: the command sat at controller.torque_limit in " + std::to_string(w.count) +
                " steps, first at t = 0 s (|tau| = 0.5 N m)");  // the t = 0 record, six digits
  expect_only(s, WarningKind::kTorqueSaturation);
}

TEST(Warnings, UnderResolvedShape) {
  // a constant-curvature start of 5 rad/m on 8 intervals: 0.625 rad between neighbouring nodes
  const ScenarioSpec spec = load_repo_scenario(
      "scenarios/paper/seq1.yaml", {"plant.nodes=8", "plant.initial={kind: constant_curvature, kappa: [5, 0]}",
                                    "sensors.angle_network.width=0.25",  // >= one grid interval, 1/8 m
                                    "phases[0].duration=0.05", "output.snapshots=[]"});
  Counter ref([](const Model& m, const Data& d, double& v) {
    const auto& w = d.plant.w[0];
    v = 0.0;
    for (int i = 1; i < m.plant.n_nodes; ++i) v = std::max(v, std::abs(w(i) - w(i - 1)));
    return v > 0.5;
  });
  const RunSummary s = run_with(spec, &ref);
  const WarningStat& w = s.warnings[WarningKind::kUnderResolved];
  ASSERT_GT(w.count, 0);
  EXPECT_EQ(w.count, ref.stat.count);
  EXPECT_EQ(w.first_time, 0.0);
  EXPECT_EQ(w.worst, ref.stat.worst);
  EXPECT_GE(w.worst, 0.625 - 1e-12);
  // the initial shape alone: 5 rad/m x 1/8 m
  const Model m = compile(spec);
  Data d = make_data(m);
  check_warnings(m, d);
  EXPECT_EQ(d.warnings[WarningKind::kUnderResolved].count, 1);
  EXPECT_NEAR(d.warnings[WarningKind::kUnderResolved].worst, 0.625, 1e-12);
  EXPECT_TRUE(starts_with(warning_message(WarningKind::kUnderResolved, w),
                          "under-resolved shape: neighbouring tangents more than 0.5 rad apart in "));
}

TEST(Warnings, UnderResolvedShapeIn3DUsesTheTangentAngle) {
  // 3-D: a step of 0.4 rad in theta and 0.4 rad in q is not a 0.8 rad turn; the tangent angle decides
  const ScenarioSpec spec = load_repo_scenario("scenarios/paper/problem_b_coil.yaml",
                                               {"plant.nodes=8", "plant.initial={kind: constant_curvature, kappa: [4.4, 4.4]}",
                                                "phases[0].duration=0.002", "output.snapshots=[]"});
  Counter ref([](const Model& m, const Data& d, double& v) {
    v = 0.0;
    for (int i = 1; i < m.plant.n_nodes; ++i) {
      const double c = kinematics::tangent(d.plant.w[0](i), d.plant.w[1](i))
                           .dot(kinematics::tangent(d.plant.w[0](i - 1), d.plant.w[1](i - 1)));
      v = std::max(v, std::acos(std::clamp(c, -1.0, 1.0)));
    }
    return v > 0.5;
  });
  const RunSummary s = run_with(spec, &ref);
  const WarningStat& w = s.warnings[WarningKind::kUnderResolved];
  EXPECT_EQ(w.count, ref.stat.count);
  ASSERT_GT(w.count, 0);
  EXPECT_EQ(w.first_time, ref.stat.first_time);
  EXPECT_EQ(w.worst, ref.stat.worst);
  EXPECT_LT(w.worst, 0.8);  // below the sum of the two angle steps
}

TEST(Warnings, SingularPosition) {
  // q(l) = pi/2 - pi/2 = 0 at the tip: the tangent along +Y, theta undefined
  const ScenarioSpec spec = load_repo_scenario(
      "scenarios/paper/problem_b_coil.yaml",
      {"plant.initial={kind: constant_curvature, kappa: [0, -1.5707963267948966]}", "phases[0].duration=0.01",
       "output.snapshots=[]"});
  Counter ref([](const Model& m, const Data& d, double& v) {
    v = 1.0;
    for (int i = 0; i < m.plant.n_nodes; ++i)
      if (std::abs(std::sin(d.plant.w[1](i))) < 1e-6) return true;
    return false;
  });
  const RunSummary s = run_with(spec, &ref);
  const WarningStat& w = s.warnings[WarningKind::kSingularPosition];
  ASSERT_GT(w.count, 0);
  EXPECT_EQ(w.count, ref.stat.count);
  EXPECT_EQ(w.first_time, 0.0);
  EXPECT_EQ(warning_message(WarningKind::kSingularPosition, w),
            "singular position: the arm reached the chart singularity sin q = 0 (theta undefined) in " +
                std::to_string(w.count) + " step" + (w.count == 1 ? "" : "s") + ", first at t = 0 s");
}

// the chain, open loop with a constant tip torque (EI = 0.1: 2 N m bends it to ~20 rad/m, beyond the faces'
// contact curvature 11.8 rad/m)
std::vector<std::string> chain_open_loop(double torque, std::vector<std::string> extra) {
  std::vector<std::string> o = {"phases[0].controller.kind=none",
                                "phases[0].torque={kind: constant, value: [" + std::to_string(torque) + ", 0]}",
                                "phases[0].duration=0.3", "output.snapshots=[]"};
  o.insert(o.end(), extra.begin(), extra.end());
  return o;
}

TEST(Warnings, VertebraFaceContact) {
  const ScenarioSpec spec = load_repo_scenario("scenarios/chain/seq1.yaml", chain_open_loop(2.0, {}));
  Counter ref([](const Model& m, const Data& d, double& v) {
    int n = 0;  // joints bent beyond the contact angle (2-D: one DOF per joint, its angle the bend)
    for (int i = 0; i < m.chain.n_links; ++i)
      if (std::abs(d.chain.q(i)) >= m.chain.contact_angle) ++n;
    v = n;
    return n > 0;
  });
  const RunSummary s = run_with(spec, &ref);
  ASSERT_EQ(s.status, RunStatus::kFinished) << s.message;
  const WarningStat& w = s.warnings[WarningKind::kFaceContact];
  ASSERT_GT(w.count, 0);
  EXPECT_EQ(w.count, ref.stat.count);
  EXPECT_EQ(w.first_time, ref.stat.first_time);
  EXPECT_EQ(w.worst, ref.stat.worst);
  EXPECT_TRUE(starts_with(warning_message(WarningKind::kFaceContact, w),
                          "vertebra face contact: joints bent beyond the contact angle"));
  // a torque that bends it to 5 rad/m only: no contact
  const RunSummary ok = run_with(load_repo_scenario("scenarios/chain/seq1.yaml", chain_open_loop(0.5, {})), nullptr);
  EXPECT_EQ(ok.warnings[WarningKind::kFaceContact].count, 0);
}

TEST(Warnings, MotorCurrentSaturation) {
  // tendons on the DC motor: i = tau / r_c * r_p / (G k_t) = 2 / 0.025 * 0.01 / (33 * 0.0302) = 0.8027 A > 0.5 A
  const ScenarioSpec spec = load_repo_scenario(
      "scenarios/chain/seq1.yaml",
      chain_open_loop(0.8, {"plant.chain.actuator=tendon_motor", "plant.chain.motor.current_limit=0.25"}));
  const RunSummary s = run_with(spec, nullptr);
  ASSERT_EQ(s.status, RunStatus::kFinished) << s.message;
  const WarningStat& w = s.warnings[WarningKind::kCurrentSaturation];
  const double i_cmd = 0.8 / 0.025 * 0.01 / (33.0 * 0.0302);
  // the command is held from the first step on: every state after t = 0
  EXPECT_EQ(w.count, static_cast<long long>(std::llround(0.3 / 1e-4)));
  EXPECT_NEAR(w.first_time, 1e-4, 1e-15);
  EXPECT_NEAR(w.worst, i_cmd, 1e-12);
  EXPECT_TRUE(starts_with(warning_message(WarningKind::kCurrentSaturation, w),
                          "motor current saturation: the current command exceeded motor.current_limit in 3000 steps"));
  // within the limit: none
  const RunSummary ok = run_with(
      load_repo_scenario("scenarios/chain/seq1.yaml", chain_open_loop(0.8, {"plant.chain.actuator=tendon_motor"})),
      nullptr);
  EXPECT_EQ(ok.warnings[WarningKind::kCurrentSaturation].count, 0);
}

TEST(Warnings, FilmAdcSaturationOfTheFilmTheLawReads) {
  // Theorem 2 on the distal segment's film towards -3 rad/m; an amplifier gain of 80 fills the ADC at ~1 rad/m
  const ScenarioSpec spec = load_repo_scenario(
      "scenarios/chain/seq1.yaml",
      {"controller.kind=theorem2", "controller.film_segment=2", "controller.kappa_tip=[-3, 0]",
       "plant.chain.film.gain=80", "phases[0].duration=0.05", "output.snapshots=[]"});
  Counter ref([](const Model&, const Data& d, double& v) {
    const auto& f = d.chain.films[1];
    v = std::abs(f.curvature);
    return f.saturated;
  });
  const RunSummary s = run_with(spec, &ref);
  const WarningStat& w = s.warnings[WarningKind::kFilmSaturation];
  ASSERT_GT(ref.stat.count, 0) << s.message;
  EXPECT_EQ(w.count, ref.stat.count);
  EXPECT_EQ(w.first_time, ref.stat.first_time);
  EXPECT_EQ(w.worst, ref.stat.worst);
  EXPECT_GT(w.worst, 1.0);  // the film saturates above ~1 rad/m
  EXPECT_TRUE(starts_with(warning_message(WarningKind::kFilmSaturation, w),
                          "film ADC saturation: the thick-film sensor the law reads clipped in "));
}

// a check by hand: the function the loop calls can be called after each step() by a user stepping alone
TEST(Warnings, CheckWarningsByHandMatchesTheLoop) {
  const ScenarioSpec spec = load_repo_scenario(
      "scenarios/paper/seq1.yaml", {"controller.timing=sampled", "controller.rate_hz=10000", "integrator.dt=1e-4",
                                    "controller.torque_limit=0.5", "phases[0].duration=0.2", "output.snapshots=[]"});
  const Model m = compile(spec);
  Data d = make_data(m);
  check_warnings(m, d);
  while (step(m, d) == RunStatus::kRunning) check_warnings(m, d);
  if (d.status == RunStatus::kFinished) check_warnings(m, d);
  Data d2 = make_data(m);
  const RunSummary s = run(m, d2, {});
  for (int k = 0; k < kWarningKinds; ++k) {
    EXPECT_EQ(d.warnings.stat[static_cast<std::size_t>(k)].count, s.warnings.stat[static_cast<std::size_t>(k)].count);
    EXPECT_EQ(d.warnings.stat[static_cast<std::size_t>(k)].first_time,
              s.warnings.stat[static_cast<std::size_t>(k)].first_time);
  }
}

// kSampledLoopUnstable reads PhaseDesign::zoh_spectral_radius: the reproduction, the defaults sampled at
// 1 kHz with Theorem 1 (k2 = 8), diverges at 0.024 s
TEST(Warnings, SampledLoopUnstable) {
  const ScenarioSpec spec = load_repo_scenario(
      "scenarios/paper/seq1.yaml",
      {"controller.timing=sampled", "controller.rate_hz=1000", "phases[0].duration=0.1", "output.snapshots=[]"});
  const RunSummary s = run_with(spec, nullptr);
  const WarningStat& w = s.warnings[WarningKind::kSampledLoopUnstable];
  EXPECT_EQ(w.count, 1);
  EXPECT_EQ(w.first_time, 0.0);
  EXPECT_GT(w.worst, 1.0);
  EXPECT_TRUE(starts_with(warning_message(WarningKind::kSampledLoopUnstable, w),
                          "sampled loop unstable: the zero-order-hold closed loop of 1 phase has spectral radius "));
}

}  // namespace
}  // namespace tentacle
