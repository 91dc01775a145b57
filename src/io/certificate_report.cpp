// Text and JSON forms of check-gains (layout documented in certificate_report.hpp).
#include "tentacle/io/certificate_report.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

namespace tentacle {

namespace {

using nlohmann::json;

const char* channel_name(int ch) { return ch == 0 ? "theta" : "q"; }

std::string g4(double x) { return fmt::format("{:.4g}", x); }

std::string matrix(const Eigen::Matrix2d& m) {
  return fmt::format("[{} {}; {} {}]", g4(m(0, 0)), g4(m(0, 1)), g4(m(1, 0)), g4(m(1, 1)));
}

std::string intervals(const std::vector<AlphaInterval>& iv) {
  std::string s;
  for (const auto& i : iv) {
    if (!s.empty()) s += " U ";
    s += fmt::format("{}{}, {}{}", i.lo_at_grid_end ? "[" : "(", g4(i.lo), g4(i.hi), i.hi_at_grid_end ? "]" : ")");
  }
  return s;
}

const char* variant_title(CertificateVariant v) {
  switch (v) {
    case CertificateVariant::kTheorem1Printed: return "printed   ((4.3), (4.4), (A2.2))";
    case CertificateVariant::kTheorem1Corrected: return "corrected ((C1)-(C3))";
    case CertificateVariant::kTheorem2Printed: return "printed   ((4.6)-(4.8), no Q in the paper)";
    case CertificateVariant::kTheorem2Corrected: return "corrected ((B1)-(B3))";
  }
  return "";
}

void scan_text(std::string& o, const AlphaScan& s, bool holds, bool printed_q) {
  const CertificatePoint& p = s.at;
  if (holds) {
    o += fmt::format("      alpha in {}   alpha* = {}", intervals(s.feasible), g4(p.alpha));
  } else {
    o += fmt::format("      no feasible alpha on the grid; closest alpha = {}", g4(p.alpha));
  }
  if (p.gamma) o += fmt::format("   gamma* = {} 1/s{}", g4(*p.gamma), printed_q ? " (printed Q: not a guarantee)" : "");
  o += "\n";
  o += fmt::format("      P = {}   lambda(P) = {}, {}\n", matrix(p.P), g4(p.P_eigenvalues(0)), g4(p.P_eigenvalues(1)));
  if (p.Q) {
    o += fmt::format("      Q = {}   lambda(Q) = {}, {}\n", matrix(*p.Q), g4((*p.Q_eigenvalues)(0)),
                     g4((*p.Q_eigenvalues)(1)));
  }
  for (const auto& q : p.inequalities) {
    o += fmt::format("        {:<7} {:<6} margin {:>11}  rel {:>9}   {}{}\n", q.id, q.holds() ? "holds" : "FAILS",
                     g4(q.margin()), g4(q.relative_margin()), q.formula, q.defining ? "" : "  [reported only]");
  }
}

void synthesis_text(std::string& o, const char* label, const GainSynthesis& s, int theorem) {
  const char* k1u = theorem == 1 ? "N/rad" : "N m^2/rad";
  const char* k2u = theorem == 1 ? "N s/rad" : "N m^2 s/rad";
  o += fmt::format("    {} (gamma >= {} 1/s, {}):\n", label, g4(s.gamma_requested), s.ordering);
  if (s.found) {
    o += fmt::format("      k1 = {} {}   k2 = {} {}   at alpha = {}, gamma = {} 1/s\n", g4(s.k1), k1u, g4(s.k2), k2u,
                     g4(s.alpha), g4(s.gamma));
  } else {
    o += fmt::format("      none: {}\n", s.reason);
  }
  o += fmt::format("      sup of gamma over all gains: {} 1/s\n", g4(s.gamma_supremum));
}

void check_text(std::string& o, const ChannelCheck& c) {
  const CertificateTarget& t = c.target;
  const CertificateChannel& in = t.inputs;
  const int th = t.controller == ControllerKind::kTheorem1 ? 1 : 2;
  o += fmt::format("\nphase {} \"{}\"   Theorem {}   channel {}\n", t.phase_index, t.phase_name, th, channel_name(t.channel));
  o += fmt::format("  plant     I_rho = {} kg m   EI = {} N m^2   b = {} N s/rad   c = {} N/rad   sigma_C = {:+d}\n",
                   g4(in.I_rho), g4(in.EI), g4(in.b), g4(in.c), in.sigma_c);
  if (th == 1) {
    o += fmt::format("            Lambda = {} 1/m^2 (w = {} m)   S = EI Lambda - sigma_C c = {} N/rad\n", g4(in.Lambda),
                     g4(t.sensor_width), g4(theorem1_stiffness(in)));
    o += fmt::format("  gains     k1 = {} N/rad   k2 = {} N s/rad   M = {}\n", g4(in.k1), g4(in.k2), g4(in.M));
  } else {
    o += fmt::format("            l = {} m (moving part)\n", g4(in.l));
    o += fmt::format("  gains     K1 = {} N m^2/rad   K2 = {} N m^2 s/rad   M = {}\n", g4(in.k1), g4(in.k2), g4(in.M));
  }
  const ReducedPoles& p = c.poles;
  auto pole = [](std::complex<double> z) {
    return z.imag() == 0.0 ? g4(z.real()) : fmt::format("{}{:+.4g}i", g4(z.real()), z.imag());
  };
  o += fmt::format("  poles     {} s^2 + {} s + {} = 0:   {}, {} 1/s   ({})\n", g4(p.mass), g4(p.damping), g4(p.stiffness),
                   pole(p.slow), pole(p.fast), p.stable() ? "stable" : "UNSTABLE");
  for (const CertificateReport* r : {&c.printed, &c.corrected}) {
    o += fmt::format("  {}   {}\n", variant_title(r->variant), r->holds() ? "HOLDS" : "FAILS");
    scan_text(o, r->scan, r->holds(), r->variant == CertificateVariant::kTheorem1Printed);
    if (r->with_p_condition) {
      o += fmt::format("    with P > 0 instead of {}:   {}\n", th == 1 ? "(A2.2)" : "(4.8)",
                       r->with_p_condition->holds() ? "holds" : "fails");
      const AlphaScan& w = *r->with_p_condition;
      if (w.holds()) {
        o += fmt::format("      alpha in {}   alpha* = {}", intervals(w.feasible), g4(w.at.alpha));
        o += w.at.gamma ? fmt::format("   gamma* = {} 1/s{}\n", g4(*w.at.gamma), th == 1 ? " (printed Q)" : "")
                        : std::string("\n");
      }
    }
    if (r->failure) {
      const FailureExplanation& f = *r->failure;
      o += fmt::format("    binding {} at alpha = {}: margin {} (relative {})\n", f.binding_id, g4(f.alpha), g4(f.margin),
                       g4(f.relative_margin));
      if (!f.never_hold.empty()) o += fmt::format("    never satisfied on the grid: {}\n", fmt::join(f.never_hold, " "));
      if (!f.fix.empty())
        o += fmt::format("    fix for the binding inequality alone (necessary, not sufficient: re-check the others): {}\n",
                         f.fix);
    }
  }
  if (c.suggestion) synthesis_text(o, "smallest certified gains at this M", *c.suggestion, th);
  if (c.synthesis) synthesis_text(o, "synthesis", *c.synthesis, th);
}

json matrix_json(const Eigen::Matrix2d& m) { return json::array({{m(0, 0), m(0, 1)}, {m(1, 0), m(1, 1)}}); }

json scan_json(const AlphaScan& s) {
  json j;
  j["feasible_alpha"] = json::array();
  for (const auto& i : s.feasible) {
    j["feasible_alpha"].push_back(
        {{"lo", i.lo}, {"hi", i.hi}, {"lo_at_grid_end", i.lo_at_grid_end}, {"hi_at_grid_end", i.hi_at_grid_end}});
  }
  const CertificatePoint& p = s.at;
  j["alpha_star"] = p.alpha;
  j["gamma_star"] = p.gamma ? json(*p.gamma) : json(nullptr);
  j["P"] = matrix_json(p.P);
  j["P_eigenvalues"] = {p.P_eigenvalues(0), p.P_eigenvalues(1)};
  j["Q"] = p.Q ? matrix_json(*p.Q) : json(nullptr);
  j["Q_eigenvalues"] = p.Q_eigenvalues ? json({(*p.Q_eigenvalues)(0), (*p.Q_eigenvalues)(1)}) : json(nullptr);
  j["inequalities"] = json::array();
  for (const auto& q : p.inequalities) {
    j["inequalities"].push_back({{"id", q.id}, {"formula", q.formula}, {"lhs", q.lhs}, {"rhs", q.rhs},
                                 {"margin", q.margin()}, {"relative_margin", q.relative_margin()},
                                 {"holds", q.holds()}, {"defining", q.defining}});
  }
  return j;
}

json report_json(const CertificateReport& r) {
  json j = scan_json(r.scan);
  j["variant"] = std::string(to_string(r.variant));
  j["holds"] = r.holds();
  j["with_p_condition"] = r.with_p_condition ? scan_json(*r.with_p_condition) : json(nullptr);
  if (r.failure) {
    const FailureExplanation& f = *r.failure;
    j["failure"] = {{"binding", f.binding_id}, {"alpha", f.alpha}, {"margin", f.margin},
                    {"relative_margin", f.relative_margin}, {"never_hold", f.never_hold}, {"fix", f.fix},
                    {"text", f.text}};
  } else {
    j["failure"] = nullptr;
  }
  return j;
}

json synthesis_json(const std::optional<GainSynthesis>& s) {
  if (!s) return nullptr;
  return {{"gamma_requested", s->gamma_requested}, {"found", s->found}, {"k1", s->k1}, {"k2", s->k2},
          {"alpha", s->alpha}, {"gamma", s->gamma}, {"gamma_supremum", s->gamma_supremum},
          {"gamma_supremum_alpha", s->gamma_supremum_alpha}, {"ordering", s->ordering}, {"reason", s->reason}};
}

}  // namespace

int check_gains_exit_status(const CheckGainsResult& r) { return r.corrected_hold() ? 0 : 1; }

std::string certificate_to_text(const CheckGainsResult& r) {
  std::string o = fmt::format("check-gains: scenario \"{}\"\n", r.scenario);
  o += fmt::format("alpha grid {} .. {}, {} points per decade. gamma = lambda_min(Q) / lambda_max(P): "
                   "|z(t)| <= sqrt(cond P) exp(-gamma t) |z(0)|, V = z'Pz/2 <= V(0) exp(-2 gamma t).\n",
                   g4(r.grid.alpha_min), g4(r.grid.alpha_max), r.grid.points_per_decade);
  for (const auto& n : r.notes) o += "note: " + n + "\n";
  for (const auto& c : r.checks) check_text(o, c);
  std::size_t failing = 0;
  for (const auto& c : r.checks) failing += c.corrected.holds() ? 0 : 1;
  o += fmt::format("\nverdict: corrected conditions {} for {} of {} checked channel(s) -> exit status {}\n",
                   failing == 0 ? "hold" : "FAIL", failing == 0 ? r.checks.size() : failing, r.checks.size(),
                   check_gains_exit_status(r));
  return o;
}

std::string certificate_to_json(const CheckGainsResult& r) {
  json j;
  j["scenario"] = r.scenario;
  j["synthesis_gamma"] = r.synth_gamma ? json(*r.synth_gamma) : json(nullptr);
  j["alpha_grid"] = {{"min", r.grid.alpha_min}, {"max", r.grid.alpha_max}, {"points_per_decade", r.grid.points_per_decade}};
  j["corrected_hold"] = r.corrected_hold();
  j["exit_status"] = check_gains_exit_status(r);
  j["notes"] = r.notes;
  j["checks"] = json::array();
  for (const auto& c : r.checks) {
    const CertificateTarget& t = c.target;
    const CertificateChannel& in = t.inputs;
    const ReducedPoles& p = c.poles;
    j["checks"].push_back(
        {{"phase_index", t.phase_index}, {"phase", t.phase_name}, {"channel", channel_name(t.channel)},
         {"theorem", t.controller == ControllerKind::kTheorem1 ? 1 : 2},
         {"inputs", {{"I_rho", in.I_rho}, {"EI", in.EI}, {"b", in.b}, {"c", in.c}, {"sigma_c", in.sigma_c},
                     {"Lambda", in.Lambda}, {"sensor_width", t.sensor_width}, {"l", in.l}, {"k1", in.k1},
                     {"k2", in.k2}, {"M", in.M}}},
         {"poles", {{"mass", p.mass}, {"damping", p.damping}, {"stiffness", p.stiffness},
                    {"slow", {p.slow.real(), p.slow.imag()}}, {"fast", {p.fast.real(), p.fast.imag()}},
                    {"stable", p.stable()}}},
         {"printed", report_json(c.printed)}, {"corrected", report_json(c.corrected)},
         {"synthesis", synthesis_json(c.synthesis)}, {"suggestion", synthesis_json(c.suggestion)}});
  }
  return j.dump(2) + "\n";
}

}  // namespace tentacle
