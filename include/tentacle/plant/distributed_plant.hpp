#pragma once
/// \file distributed_plant.hpp
/// The paper's distributed arm model (3.1)-(3.3) as a method-of-lines plant (spec §3).
///
/// Per channel ch in {theta, q}, on the active interval s in (s_a, l):
///
///   I_rho w_tt = EI w_ss - b w_t + sigma_C c (w - w_r) + h(w),        EI w_s(t, l) = tau(t),
///
/// with w_r = pi/2 (straight, vertical), base either clamped, w(t, 0) = w_r (default), or the paper's
/// neumann w_s(t, 0) = 0 (spec §3.2). sigma_C = +1 is the paper's printed "+C omega" (a negative stiffness,
/// spec §3.1). h is the paper's gravity h_theta = rho_b g A int_0^s cos(theta) sin(q) ds (and by analogy
/// h_q = rho_b g A int_0^s sin(theta) cos(q) ds), the physical one -rho_b g (l - s) (cos th sin q,
/// sin th cos q), or off (spec §3.3).
///
/// Space: nodes s_n = n ds, n = 0..N, ds = l / N, second-order differences; the tip torque enters through a
/// ghost node w_{N+1} = w_{N-1} + 2 ds tau / EI, so w_ss,N = (2 w_{N-1} - 2 w_N + 2 ds tau / EI) / ds^2.
/// With the trapezoid weights mu_n (ds inside, ds/2 at a free end) this is the exact Euler-Lagrange
/// system of the discrete energy `energy()`, so it conserves energy when b = 0, h = 0, tau = 0.
///
/// Locking (spec §3.3): a locked segment has its nodes frozen (w_t = 0). Locked segments form a proximal
/// prefix (the free part then starts clamped at the lock angle w(s_a)), a distal suffix (the free part ends
/// at s_k with EI w_s(s_k^-) = tau: a pure couple passes through the rigid locked part, whose angles then
/// follow w(s_k) rigidly, its inertia neglected), or everything. `PlantLayout` describes one such pattern.
///
/// Time: `IntegratorScheme::kArs222` is the L-stable, stiffly accurate IMEX Runge-Kutta scheme ARS(2,2,2) of
/// Ascher, Ruuth and Spiteri (1997): the linear part (elasticity, C term, damping, boundary torque including
/// a linear feedback law) is implicit, gravity h is explicit. Two implicit stages and two gravity evaluations
/// per step. Each implicit stage is one tridiagonal solve plus a rank-one Sherman-Morrison correction for
/// the feedback, so a step costs O(N) and does not allocate.
///
/// `IntegratorScheme::kSbdf2` is the second-order semi-implicit BDF (IMEX BDF2, "SBDF" of Ascher, Ruuth and
/// Wetton 1995) with y = (w, v), f_I the same implicit linear part and f_E = (0, h / I_rho):
///   (3 y_{n+1} - 4 y_n + y_{n-1}) / (2 dt) = f_I(y_{n+1}) + 2 f_E(y_n) - f_E(y_{n-1}),
/// i.e. ONE implicit stage with the coefficient 2 dt / 3 (the same tridiagonal + rank-one structure) and ONE
/// gravity evaluation per step, about half the cost of ARS222. Why it is safe here: the implicit part is
/// BDF2, A-stable with R(inf) = 0 (both roots of (3 - 2z) x^2 - 4 x + 1 = 0 tend to 0 as z -> -inf), so the
/// very stiff modes of the feedback through a tip curvature sensor (Problem B: eigenvalues near -3.7e7 1/s
/// at N = 96, dt = 1 ms gives z = -3.7e4) are damped in one step, like ARS222's; the explicit part is the
/// smooth, weak gravity term. Its error constant is larger (BDF2's principal root is e^z + z^3/3 + ...) and
/// its temporal error about 8x ARS222's at equal dt (tests/sim/temporal_order_test.cpp), yet far below the
/// spatial error at N = 96: the paper scenarios stay within 1 mrad of a converged run at dt = 1 ms
/// (tests/sim/reference_test.cpp), so it is the default (scenario_spec.hpp).
/// Restart rule: BDF2 needs y_{n-1}, h(w_{n-1}) from a smooth solution of the SAME system. The history lives
/// in DistributedData (w_prev, v_prev, h_prev, preallocated) and is dropped by make_distributed_data,
/// set_layout, set_feedback and restart_history (phase changes, new law, state edited by hand), and by a
/// jump of the torque offset: a held offset (`BoundaryTorque::offset`, e.g. a new sampled command) that
/// differs from the previous step's, or a schedule step (`TorqueSchedule::jumps_in`) inside the previous
/// step. A step without history is one ARS222 step (second order, one-step), which then fills the history.
/// So a sampled controller that issues a new command every step makes every step an ARS222 step.
/// Both IMEX schemes return the end-of-step torque from the last stage's Sherman-Morrison scalar (no extra
/// pass); with a rigid locked suffix its feedback is folded into the last free node (`SuffixFeedback`), so the
/// stage's torque is the law at the end-of-step state, suffix included (the recorded torque is the applied one).
///
/// `IntegratorScheme::kRk4` is classical explicit RK4 for cross-checks (stable only for small dt).

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "tentacle/core/tridiagonal.hpp"
#include "tentacle/plant/torque_schedule.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle {

/// Where the free (integrated) nodes are for one lock pattern.
struct PlantLayout {
  int first_free = 0;        ///< first integrated node
  int last_free = 0;         ///< last integrated node (the tip node N unless a distal suffix is locked)
  bool neumann_left = false; ///< node first_free has the base condition w_s = 0 (no node to its left)
  bool all_locked = false;   ///< nothing moves
  std::vector<int> locked;   ///< 1-based locked segments
  [[nodiscard]] int n_free() const { return all_locked ? 0 : last_free - first_free + 1; }
};

/// Computes the layout of a lock pattern; `locked` must be a validated prefix/suffix/all pattern.
PlantLayout make_layout(const PlantSpec& plant, const std::vector<int>& locked);

/// One pre-factored implicit stage of the IMEX schemes for one channel and coefficient g: the stage
///   W = Rw + g V,  V = Rv + g (A W - beta V + source + left coupling + tip_gain e_last tau)
/// is the tridiagonal system `matrix` V = Rv + g (A Rw + ...) plus the torque's column `u`.
struct ImplicitStage {
  double g = 0.0;      ///< stage coefficient, s: (1 - 1/sqrt 2) dt (ARS222) or 2 dt / 3 (SBDF2); 0 = not built
  Tridiagonal matrix;  ///< (1 + g beta) I - g^2 A
  Eigen::VectorXd u;   ///< matrix^{-1} (g tip_gain e_last) (n_free): the torque's column, for Sherman-Morrison
};

/// The compiled linear operator of one channel for one lock pattern and time step.
struct ChannelOperator {
  // A = (EI D2 + sigma_C c) / I_rho on the free nodes (tridiagonal, the rows as described above)
  Eigen::VectorXd a_lower, a_diag, a_upper;  ///< (n_free)
  double a_off = 0.0;          ///< = a_lower = a_upper on the interior rows 1..n_free-2 (uniform grid), 1/s^2
  double a_mid = 0.0;          ///< = a_diag on every row, 1/s^2
  double left_coupling = 0.0;  ///< multiplies the frozen w[first_free - 1] into row 0 (Dirichlet left)
  double source = 0.0;         ///< constant term -sigma_C c w_r / I_rho on every free row
  double tip_gain = 0.0;       ///< 2 / (I_rho ds): the torque's contribution to w_tt at the last free node
  double beta = 0.0;           ///< b / I_rho, 1/s
  ImplicitStage ars;           ///< g = (1 - 1/sqrt 2) dt: ARS222, and SBDF2's restart steps (kArs222, kSbdf2)
  ImplicitStage bdf;           ///< g = 2 dt / 3: SBDF2 (kSbdf2 only)
};

/// Immutable description of the distributed plant: grid, coefficients, one operator set per lock pattern.
struct DistributedModel {
  PlantSpec spec;                       ///< the validated plant section
  IntegratorScheme scheme = IntegratorScheme::kSbdf2;
  double dt = 1e-3;                     ///< s
  double max_angle = 1e3;               ///< rad: divergence guard
  int n_channels = 1;                   ///< 1 (planar: theta) or 2 (theta, q)
  int n_nodes = 0;                      ///< N + 1
  double ds = 0.0;                      ///< l / N, m
  Eigen::VectorXd s;                    ///< node arc lengths (n_nodes), m
  std::array<ChannelParams, 2> params;  ///< theta, q
  double sigma_c = 1.0;                 ///< c_sign
  std::vector<PlantLayout> layouts;     ///< one per distinct lock pattern (index = layout id)
  std::vector<std::array<ChannelOperator, 2>> ops;  ///< ops[layout][channel]
  // external loads and a rotated base (plant/loads.hpp, set_distributed_loads); empty / false: none
  Eigen::Matrix3Xd load_resultant;      ///< R_i: force of every load beyond node i, base coordinates (3 x n_nodes), N
  bool gravity_in_loads = false;        ///< physical gravity of a rotated base is part of load_resultant
  Eigen::Matrix3d base_rotation = Eigen::Matrix3d::Identity();  ///< world_R_base (plant.base_pose)
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();      ///< world position of the clamp, m
};

/// The boundary torque during one step, per channel:
///   tau_ch(t, w, v) = offset_ch(t) + a_ch . w + b_ch . v
/// offset from `schedule` (open loop, evaluated at each stage time) when set, else the constant `offset`
/// (a held sampled command); a, b (over all n_nodes) are a linear feedback law evaluated implicitly
/// (the paper's continuous controller), or null. The pointers must outlive the step.
struct BoundaryTorque {
  const TorqueSchedule* schedule = nullptr;
  double schedule_t0 = 0.0;            ///< phase start time, s (schedule times are phase-relative)
  Channels offset{0.0, 0.0};
  std::array<const Eigen::VectorXd*, 2> a{nullptr, nullptr};
  std::array<const Eigen::VectorXd*, 2> b{nullptr, nullptr};
};

/// Outcome of one step (numerical failure is a value, never an exception).
/// kSingularFeedback: the linear feedback law makes an implicit stage singular, 1 - c . u of the Sherman-Morrison
/// correction vanishes relative to its terms (|1 - c.u| <= 1e-10 (1 + |c.u|)): the law's gain on the tip is
/// such that the stage has no unique solution; reduce the gains or integrator.dt.
enum class PlantStatus { kOk, kNonFinite, kDiverged, kSingularFeedback };

/// The Sherman-Morrison data of the linear feedback for one implicit stage coefficient g on the active
/// layout: c = g a + b restricted to the free nodes (the torque's row), and c . u.
struct FeedbackCache {
  std::array<Eigen::VectorXd, 2> c;  ///< (n_nodes, the first n_free entries used)
  std::array<double, 2> cu{0.0, 0.0};
};

/// The feedback of a rigid locked suffix folded into its last free node L (spec §3.3): the suffix nodes follow
/// w_i = w_L + (lock_ref_i - lock_ref_L), v_i = v_L, so the law
///   a . w + b . v = a_{<=L} . w_{<=L} + a_sum w_L + a_const + b_{<=L} . v_{<=L} + b_sum v_L
/// with a_sum = sum_{i>L} a_i, b_sum = sum_{i>L} b_i, a_const = sum_{i>L} a_i (lock_ref_i - lock_ref_L). Every
/// scheme (implicit stages and RK4 right-hand side) applies this same law; zero without a suffix.
struct SuffixFeedback {
  bool active = false;               ///< a rigid locked suffix carries feedback
  int last_free = 0;                 ///< L
  std::array<double, 2> a_sum{0.0, 0.0}, b_sum{0.0, 0.0}, a_const{0.0, 0.0};
};

/// Everything that changes. Preallocated by make_distributed_data(); step does not allocate.
struct DistributedData {
  double t = 0.0;                        ///< s
  std::array<Eigen::VectorXd, 2> w;      ///< angles at the nodes (n_nodes), rad; q = pi/2 when planar
  std::array<Eigen::VectorXd, 2> v;      ///< angle rates (n_nodes), rad/s
  std::array<Eigen::VectorXd, 2> lock_ref;  ///< w at the start of the phase (rigid locked suffix)
  Channels tau{0.0, 0.0};                ///< torque applied at the end of the last step, N m
  int layout = 0;                        ///< active layout id
  // feedback for the active layout: the law (set_feedback copies it here: owned by value, so a DistributedData
  // can be moved) and its caches per stage coefficient
  std::array<Eigen::VectorXd, 2> fb_a, fb_b;  ///< a, b of the law (n_nodes, preallocated); valid where has_fb_*
  std::array<bool, 2> has_fb_a{false, false}, has_fb_b{false, false};
  FeedbackCache fb_ars, fb_bdf;
  SuffixFeedback fb_suffix;              ///< the locked suffix's share of the law (set_feedback)
  // SBDF2 history (restart rule in the file comment): y_{n-1} = (w_prev, v_prev) on the free nodes and
  // h_prev = h(w_{n-1}); valid only while `history` is true
  std::array<Eigen::VectorXd, 2> w_prev, v_prev, h_prev;
  bool history = false;
  Channels offset_prev{0.0, 0.0};        ///< held torque offset of the last step (a change restarts SBDF2)
  // workspace
  std::array<Eigen::VectorXd, 2> rv, i2, g1, g2, wk, vk;
  std::array<std::array<Eigen::VectorXd, 4>, 2> kw, kv;  // RK4 stages
  std::array<Eigen::VectorXd, 2> h;      ///< gravity term h at the nodes (n_nodes), N
  /// A point force at the tip s = l, base coordinates, N (zero: none): a live push (sim/perturbation.hpp
  /// set_tip_force), held until changed. It enters h like a constant tip load of DistributedModel::load_resultant
  /// (added to the resultant R_i of every node, plant/loads.hpp); a planar arm reads its x and z components.
  Eigen::Vector3d tip_force = Eigen::Vector3d::Zero();
};

/// Compiles the plant for the given lock patterns (one layout per entry). Validates its inputs first and throws
/// InputError listing every problem as `field = value: rule`: plant.length > 0, plant.nodes in [2, 100000],
/// EI > 0, I_rho > 0, b >= 0, c >= 0 per channel, c_sign = +-1, plant.segments strictly increasing and ending at
/// plant.length, integrator.dt > 0, each lock pattern a valid prefix/suffix/all set of 1-based segment indices.
/// A segment end s_k must lie on a grid node (s_k N / l an integer, to 1e-9): an off-grid end is an input error
/// naming the two nearest grid points and a plant.nodes that fits (nothing is moved silently).
/// A singular (or nearly singular: a Thomas pivot below 1e-12 of its row's terms) implicit stage matrix, which
/// happens when the C term c / I_rho outweighs the stage's damping at a large dt, is an InputError on
/// integrator.dt naming the channel and layout: the inputs have no implicit step, so no run starts (CLI exit 2).
/// Throws std::invalid_argument only for what validation cannot express (none today).
DistributedModel compile_distributed(const PlantSpec& plant, const IntegratorSpec& integ,
                                     const std::vector<std::vector<int>>& lock_patterns);

/// Allocates the data and sets the initial shape (at rest). Layout 0 active.
DistributedData make_distributed_data(const DistributedModel& m);

/// Switches to another lock pattern at the current state: remembers the lock angles and clears the
/// rates of the newly frozen nodes. Call between steps (phase change). Throws on a bad id.
void set_layout(const DistributedModel& m, DistributedData& d, int layout);

/// Declares the linear feedback law used by the following steps (null pointers: none). The rows are copied
/// into d.fb_a / d.fb_b (preallocated: no allocation; the caller's vectors need not outlive the call).
/// Precomputes the Sherman-Morrison scalars for the active layout. Call after set_layout, between steps.
void set_feedback(const DistributedModel& m, DistributedData& d, const std::array<const Eigen::VectorXd*, 2>& a,
                  const std::array<const Eigen::VectorXd*, 2>& b);

/// The declared feedback rows as BoundaryTorque pointers into d (null where none): build them per step, never
/// keep them across a move of d.
inline std::array<const Eigen::VectorXd*, 2> feedback_a(const DistributedData& d) {
  return {d.has_fb_a[0] ? &d.fb_a[0] : nullptr, d.has_fb_a[1] ? &d.fb_a[1] : nullptr};
}
inline std::array<const Eigen::VectorXd*, 2> feedback_b(const DistributedData& d) {
  return {d.has_fb_b[0] ? &d.fb_b[0] : nullptr, d.has_fb_b[1] ? &d.fb_b[1] : nullptr};
}

/// Drops the SBDF2 history: the next step is a one-step ARS222 step. Call after changing d.w or d.v by
/// hand (set_layout and set_feedback call it). No effect on the other schemes.
void restart_history(DistributedData& d);

/// Advances the state by m.dt under the torque `u` (whose a/b must be those given to set_feedback).
PlantStatus step_distributed(const DistributedModel& m, DistributedData& d, const BoundaryTorque& u);

/// Gravity term h(w) of (3.1) at every node into d.h (zero when gravity is off). No allocation.
void compute_gravity(const DistributedModel& m, DistributedData& d);

/// Discrete energy (J): sum_n mu_n [I_rho v_n^2 / 2 - sigma_C c (w_n - w_r)^2 / 2]
/// + EI sum (w_{n+1} - w_n)^2 / (2 ds) - tau_ch (w_N - w_r), summed over channels, free nodes only.
double energy(const DistributedModel& m, const DistributedData& d, const Channels& tau);

/// The initial shape of the spec sampled at the nodes (channel 0: theta, 1: q).
std::array<Eigen::VectorXd, 2> initial_shape(const DistributedModel& m);

/// Human-readable status name ("ok", "non_finite", "diverged", "singular_feedback").
const char* to_string(PlantStatus s);

}  // namespace tentacle
