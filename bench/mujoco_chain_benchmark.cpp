// The same N-link planar hinge chain in MuJoCo 2.2.2 and in our chain plant, 5 simulated seconds
// at matched accuracy. Built only when MuJoCo is found (bench/CMakeLists.txt).
//   build/bench/mujoco_chain_benchmark [--links=24,200] [--damping=0.01]
//
// Chain: N vertebrae of the rig (ChainSpec defaults, gap = 0.36 spacing), hinges about -Y with
// springs k = EI / d and dampers, gravity -Z, a constant tip couple of 1 N m about -Y from t = 0,
// starting straight at rest. The arm swings to its bent equilibrium (5 % damping in mode 1).
// Error measure: max over t = 0, 0.01, ..., 5 s of the tip-position error |r_tip - r_ref| (m), the
// reference being our integrator at dt = 2e-5 s (second order; checked against MuJoCo's Euler at
// 1e-5 s at N = 24 to show that both codes simulate the same mechanics; MuJoCo's RK4 treats the
// joint dampers explicitly and is unstable even at 1e-5 s for this chain).
// Procedure per N and per accuracy target (tip error <= 1 mm, <= 0.1 mm): for each code (MuJoCo's
// Euler = semi-implicit with implicit joint damping, MuJoCo's implicit-in-velocity, ours) the
// largest dt that meets the target (searched from the largest stable dt using the observed order),
// then each is timed by Google Benchmark (one run of 5 s). MuJoCo's stability limit is printed too.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "tentacle/plant/chain/chain_step.hpp"

using namespace tentacle;

namespace {

constexpr double kDuration = 5.0, kSample = 0.01, kTorque = 1.0;
double g_damping = -1.0;  // --damping=c overrides the rig's joint damping (N m s / rad)
using Trajectory = std::vector<Eigen::Vector3d>;

ChainModel our_model(int links, double dt) {
  ChainSpec s;
  s.links = links;
  s.gap = 0.36 / links;
  s.actuator = ChainActuator::kTipCouple;
  s.integrator.max_substep = dt;
  if (g_damping >= 0.0) s.joint_damping = g_damping;
  ChainGeometry g;
  g.segments = {1.0};
  return compile_chain(s, g);
}

Trajectory run_ours(int links, double dt) {
  const ChainModel m = our_model(links, dt);
  ChainData d = make_chain_data(m);
  ChainInput u = make_chain_input(m);
  u.torque = {kTorque, 0.0};
  Trajectory out{d.joint_positions[links]};
  const int per_sample = static_cast<int>(std::lround(kSample / dt));
  for (int s = 0; s < static_cast<int>(std::lround(kDuration / kSample)); ++s) {
    for (int i = 0; i < per_sample; ++i)
      if (chain_step(m, d, dt, u) != ChainStatus::kOk) return {};
    out.push_back(d.joint_positions[links]);
  }
  return out;
}

// MJCF of the same chain: nested bodies, hinge at each body origin, explicit inertia, no geoms.
// TinyXML limits the nesting depth of one file (~100), so the chain is split into files of 40
// bodies, each <include>-ing the next inside its innermost body (MuJoCo splices included trees).
std::vector<std::string> mjcf(const ChainModel& m, double dt, const char* integrator, const std::string& stem) {
  constexpr int kChunk = 40;
  std::vector<std::string> files;
  for (int first = 0; first < m.n_links; first += kChunk) {
    std::ostringstream x;
    x.precision(17);
    if (first == 0)
      x << "<mujoco><compiler inertiafromgeom='false'/><option timestep='" << dt << "' gravity='0 0 -9.81' integrator='"
        << integrator << "'><flag contact='disable'/></option><worldbody>";
    else
      x << "<mujoco>";
    const int last = std::min(m.n_links, first + kChunk);
    for (int i = first; i < last; ++i)
      x << "<body pos='0 0 " << (i == 0 ? 0.0 : m.spacing) << "'><joint type='hinge' axis='0 -1 0' stiffness='"
        << m.stiffness(i) << "' damping='" << m.damping(i) << "'/><inertial pos='0 0 " << 0.5 * m.spacing << "' mass='"
        << m.vertebra_mass << "' diaginertia='" << m.vertebra_inertia.x() << ' ' << m.vertebra_inertia.y() << ' '
        << m.vertebra_inertia.z() << "'/>";
    if (last < m.n_links) x << "<include file='" << stem << "_" << last << ".xml'/>";
    for (int i = first; i < last; ++i) x << "</body>";
    x << (first == 0 ? "</worldbody></mujoco>" : "</mujoco>");
    files.push_back(x.str());
  }
  return files;
}

struct Mj {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  Mj(int links, double dt, const char* integrator) {
    const auto dir = std::filesystem::temp_directory_path();
    const std::string stem = "tentacle_mj_chain_" + std::to_string(links);
    const std::vector<std::string> files = mjcf(our_model(links, dt), dt, integrator, stem);
    std::vector<std::filesystem::path> paths;
    for (std::size_t f = 0; f < files.size(); ++f) {
      paths.push_back(dir / (stem + (f == 0 ? std::string() : "_" + std::to_string(40 * f)) + ".xml"));
      std::ofstream(paths.back()) << files[f];
    }
    char err[1000] = "";
    model = mj_loadXML(paths.front().string().c_str(), nullptr, err, sizeof err);
    for (const auto& p : paths) std::filesystem::remove(p);
    if (model == nullptr) throw std::runtime_error(err);
    data = mj_makeData(model);
  }
  ~Mj() {
    mj_deleteData(data);
    mj_deleteModel(model);
  }
  Eigen::Vector3d tip(int links) const {
    const mjtNum* p = data->xpos + 3 * links;
    const mjtNum* r = data->xmat + 9 * links;
    const double d = 1.0 / links;
    return {p[0] + d * r[2], p[1] + d * r[5], p[2] + d * r[8]};
  }
};

Trajectory run_mujoco(int links, double dt, const char* integrator) {
  Mj mj(links, dt, integrator);
  mj.data->xfrc_applied[6 * links + 4] = -kTorque;  // couple about -Y on the last body (world frame)
  mj_forward(mj.model, mj.data);
  Trajectory out{mj.tip(links)};
  const int per_sample = static_cast<int>(std::lround(kSample / dt));
  for (int s = 0; s < static_cast<int>(std::lround(kDuration / kSample)); ++s) {
    for (int i = 0; i < per_sample; ++i) mj_step(mj.model, mj.data);
    mj_kinematics(mj.model, mj.data);
    const Eigen::Vector3d t = mj.tip(links);
    if (!t.allFinite() || t.norm() > 10.0) return {};
    out.push_back(t);
  }
  return out;
}

double error(const Trajectory& a, const Trajectory& b) {
  if (a.size() != b.size()) return INFINITY;
  double e = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, (a[i] - b[i]).norm());
  return e;
}

double wall(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<int> parse_links(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]).rfind("--damping=", 0) == 0) g_damping = std::stod(std::string(argv[i]).substr(10));
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a.rfind("--links=", 0) == 0) {
      std::vector<int> out;
      std::stringstream ss(a.substr(8));
      for (std::string t; std::getline(ss, t, ',');) out.push_back(std::stoi(t));
      return out;
    }
  }
  return {24, 200};
}

}  // namespace

// Largest dt = kSample / n (<= start, so that samples fall on steps) whose error meets `target`,
// stepping down by the observed order p.
struct Pick {
  double dt = 0.0, err = INFINITY;
};
Pick search(double start, double p, double target, const std::function<double(double)>& err_of) {
  long n = std::lround(std::ceil(kSample / start - 1e-9));
  for (int i = 0; i < 14; ++i) {
    const double dt = kSample / static_cast<double>(n), e = err_of(dt);
    if (e <= target) return {dt, e};
    const double grow = std::isfinite(e) && e < 0.1 ? std::pow(e / target, 1.0 / p) / 0.9 : 2.0;
    n = std::max(n + 1, static_cast<long>(std::ceil(static_cast<double>(n) * std::clamp(grow, 1.1, 20.0))));
  }
  return {};
}

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const std::vector<int> links_list = parse_links(argc, argv);
  const std::vector<double> targets{1e-3, 1e-4};
  for (int n : links_list) {
    const Trajectory ref = run_ours(n, 2e-5);
    if (n <= 24) {
      std::printf("N = %d: reference vs MuJoCo Euler at 1e-5 s: %.2e m (same mechanics)\n", n,
                  error(ref, run_mujoco(n, 1e-5, "Euler")));
      std::printf("N = %d: reference vs ours at 1e-5 s: %.2e m (reference converged)\n", n, error(ref, run_ours(n, 1e-5)));
    }
    struct Code {
      std::string name;
      double order;
      std::function<Trajectory(double)> run;
    };
    const std::vector<Code> codes{{"MuJoCo_Euler", 1.0, [n](double dt) { return run_mujoco(n, dt, "Euler"); }},
                                  {"MuJoCo_implicit", 1.0, [n](double dt) { return run_mujoco(n, dt, "implicit"); }},
                                  {"Ours", 2.0, [n](double dt) { return run_ours(n, dt); }}};
    for (const Code& c : codes) {
      // Stability limit: the largest dt of a coarse list whose run stays finite and within 10 cm.
      double stable = 0.0;
      for (double dt : {2e-2, 1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 3e-4, 2e-4, 1e-4, 8e-5, 5e-5, 3e-5, 2e-5}) {
        if (error(c.run(dt), ref) < 0.1) {
          stable = dt;
          break;
        }
      }
      std::printf("N = %d: %-15s largest stable dt %.1e s\n", n, c.name.c_str(), stable);
      if (stable == 0.0) continue;
      for (double target : targets) {
        const Pick pk = search(stable, c.order, target, [&](double dt) { return error(c.run(dt), ref); });
        std::printf("N = %d: %-15s tip error <= %.0e m: dt %.2e s (error %.2e m)\n", n, c.name.c_str(), target, pk.dt,
                    pk.err);
        if (pk.dt == 0.0) continue;
        const auto run = c.run;
        const double dt = pk.dt, e = pk.err;
        char label[128];
        std::snprintf(label, sizeof label, "%s/links:%d/target_mm:%g", c.name.c_str(), n, target * 1e3);
        benchmark::RegisterBenchmark(label, [run, dt, e](benchmark::State& st) {
          for (auto _ : st) benchmark::DoNotOptimize(run(dt));
          st.counters["dt_us"] = dt * 1e6;
          st.counters["tip_err_mm"] = e * 1e3;
        })->Unit(benchmark::kMillisecond)->Iterations(1);
      }
    }
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
