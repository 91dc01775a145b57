#pragma once
/// \file certificate_report.hpp
/// Text and JSON forms of `tentacle check-gains` (control/check_gains.hpp), and its exit status.
///
/// Wiring of the CLI subcommand `check-gains SCENARIO.yaml [--json] [--synthesize GAMMA]`:
///
///     const ScenarioSpec spec = load_scenario(path);                 // throws InputError
///     const CheckGainsResult r = check_gains(spec, synth_gamma);     // std::optional<double>, 1/s
///     std::fputs((json ? certificate_to_json(r) : certificate_to_text(r)).c_str(), stdout);
///     return check_gains_exit_status(r);
///
/// Text form: one block per (phase, channel): the inputs with units, the reduced closed-loop poles, then
/// per variant (printed, corrected) the verdict, the feasible alpha intervals, alpha*, gamma*, lambda_min(Q),
/// lambda_max(P), P and Q, one aligned row per inequality (holds/FAILS, margin lhs - rhs, relative margin,
/// formula), and for a failing variant the binding inequality, its margin and the fix; finally the
/// synthesis (if requested) and a verdict line. Numbers: 4 significant digits (interval edges 4 digits).
///
/// JSON form (stable keys, doubles as numbers, absent values as null):
///   { "scenario", "synthesis_gamma", "alpha_grid": {"min", "max", "points_per_decade"},
///     "corrected_hold", "exit_status", "notes": [..],
///     "checks": [ { "phase_index", "phase", "channel" ("theta"|"q"), "theorem" (1|2), "inputs": {..},
///                   "poles": {"mass", "damping", "stiffness", "slow": [re, im], "fast": [re, im], "stable"},
///                   "printed": REPORT, "corrected": REPORT, "synthesis": SYNTH|null, "suggestion": SYNTH|null } ] }
///   REPORT = { "variant", "holds", SCAN..., "with_p_condition": SCAN|null, "failure": {"binding", "alpha",
///              "margin", "relative_margin", "never_hold": [..], "fix", "text"}|null }
///   SCAN   = { "feasible_alpha": [{"lo", "hi", "lo_at_grid_end", "hi_at_grid_end"}], "alpha_star",
///              "gamma_star"|null, "P": [[..],[..]], "P_eigenvalues": [min, max], "Q"|null, "Q_eigenvalues"|null,
///              "inequalities": [{"id", "formula", "lhs", "rhs", "margin", "relative_margin", "holds", "defining"}] }
///   SYNTH  = { "gamma_requested", "found", "k1", "k2", "alpha", "gamma", "gamma_supremum",
///              "gamma_supremum_alpha", "ordering", "reason" }

#include <string>

#include "tentacle/control/check_gains.hpp"

namespace tentacle {

/// The human-readable report (ends with a newline).
std::string certificate_to_text(const CheckGainsResult& r);

/// The JSON report, pretty-printed with 2-space indent (ends with a newline).
std::string certificate_to_json(const CheckGainsResult& r);

/// 0 when the CORRECTED conditions hold for every checked phase and channel (also when nothing was
/// checked), 1 otherwise. Printed-variant verdicts and the synthesis do not change it.
int check_gains_exit_status(const CheckGainsResult& r);

}  // namespace tentacle
