#include "tentacle/sweep/sweep_plan.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tentacle/control/check_gains.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"
#include "tentacle/sim/monitor.hpp"
#include "tentacle/sim/simulation.hpp"

namespace tentacle::sweep {
namespace {

std::uint64_t fnv1a(std::uint64_t h, std::string_view s) {
  for (const unsigned char c : s) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

// the scenario of base_text with `overrides`; its reader's problems in d
ScenarioSpec read_with(const std::string& base_text, const std::vector<std::string>& overrides, Diagnostics& d) {
  return parse_scenario(base_text, overrides, d);
}

// the problems of one trial override `path=value` over the base: a problem of the path itself ("--set <path>..."),
// reported once as <field>.path, else the value's, as <value_field> = value: <problem>
void check_override(const std::string& base_text, const std::vector<std::string>& sets, const std::string& path,
                    const std::string& value, const std::string& path_field, const std::string& value_field,
                    std::set<std::string>& path_reported, Diagnostics& diags) {
  std::vector<std::string> o = sets;
  o.push_back(path + "=" + value);
  Diagnostics d;
  (void)read_with(base_text, o, d);
  for (const Diagnostic& p : d.items()) {
    if (p.field.rfind("--set " + path, 0) == 0) {  // the path: unknown key, index out of range
      if (path_reported.insert(path_field).second) diags.add(path_field, path, p.rule);
    } else {
      diags.add(value_field, value, p.to_string());
    }
  }
}

const char* channel_name(int ch) { return ch == 0 ? "theta" : "q"; }

Column col(std::string name, Column::Kind kind, int index = 0, int channel = 0, std::string final_column = "") {
  Column c;
  c.name = std::move(name);
  c.kind = kind;
  c.index = index;
  c.channel = channel;
  c.final_column = std::move(final_column);
  return c;
}

}  // namespace

std::vector<std::size_t> SweepPlan::grid_index(std::size_t i) const {
  if (i >= n_tasks) throw std::out_of_range("sweep task " + std::to_string(i) + " of " + std::to_string(n_tasks));
  std::vector<std::size_t> idx(spec.axes.size(), 0);
  std::size_t g = i / n_samples;
  if (spec.combine == Combine::kZip) {
    for (auto& x : idx) x = g;
  } else {
    for (std::size_t a = spec.axes.size(); a-- > 0;) {
      const std::size_t len = spec.axes[a].values.size();
      idx[a] = g % len;
      g /= len;
    }
  }
  return idx;
}

std::vector<std::string> SweepPlan::parameter_cells(std::size_t i) const {
  const std::vector<std::size_t> g = grid_index(i);
  std::vector<std::string> cells;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) cells.push_back(spec.axes[a].values[g[a]]);
  if (!spec.random.draws.empty()) {
    const std::vector<double>& row = draw_values[i % n_samples];
    for (const double x : row) cells.push_back(format_number(x));
  }
  if (!spec.seed_path.empty()) cells.push_back(std::to_string(task_seed(spec.seed, i)));
  return cells;
}

std::vector<std::string> SweepPlan::overrides(std::size_t i) const {
  const std::vector<std::string> cells = parameter_cells(i);
  std::vector<std::string> o = spec.sets;
  std::size_t c = 0;
  for (const AxisSpec& a : spec.axes) o.push_back(a.path + "=" + cells[c++]);
  for (const DrawSpec& d : spec.random.draws) o.push_back(d.path + "=" + cells[c++]);
  if (!spec.seed_path.empty()) o.push_back(spec.seed_path + "=" + cells[c++]);
  return o;
}

std::vector<std::string> SweepPlan::header() const {
  std::vector<std::string> h;
  h.reserve(columns.size());
  for (const Column& c : columns) h.push_back(c.name);
  return h;
}

SweepPlan make_plan(const SweepSpec& spec, const std::string& sweep_text, Diagnostics& diags) {
  SweepPlan p;
  p.spec = spec;
  p.sweep_text = sweep_text;
  // the base scenario
  if (spec.base_path.empty()) {
    p.base_text = default_scenario_yaml();
  } else {
    std::ifstream in(spec.base_path, std::ios::binary);
    if (!in) {
      diags.add("base", spec.base, "cannot read the scenario file (a path relative to the sweep file's folder)");
      return p;
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    p.base_text = ss.str();
  }
  {
    Diagnostics d;
    p.base_spec = read_with(p.base_text, spec.sets, d);
    if (d.ok()) d = validate(p.base_spec);
    for (const Diagnostic& x : d.items()) diags.add("base: " + x.field, x.value, x.rule);
    if (!d.ok()) return p;
  }
  // the sizes
  p.n_samples = std::max<std::size_t>(1, spec.random.samples);
  if (spec.axes.empty()) {
    p.n_grid = 1;
  } else if (spec.combine == Combine::kZip) {
    p.n_grid = spec.axes[0].values.size();
  } else {
    p.n_grid = 1;
    for (const AxisSpec& a : spec.axes) {
      if (a.values.empty()) {
        p.n_grid = 0;
        break;
      }
      if (p.n_grid > (std::size_t{1} << 40) / a.values.size()) {
        diags.add("axes", "", "more than 2^40 grid points");
        return p;
      }
      p.n_grid *= a.values.size();
    }
  }
  p.n_tasks = p.n_grid * p.n_samples;
  if (p.n_tasks == 0) {
    diags.add("axes", "", "an axis has no values: the sweep has no task");
    return p;
  }
  // every axis value, every draw's path, the seed's path, over the base
  std::set<std::string> reported;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    const AxisSpec& ax = spec.axes[a];
    for (std::size_t k = 0; k < ax.values.size(); ++k)
      check_override(p.base_text, spec.sets, ax.path, ax.values[k], "axes[" + std::to_string(a) + "].path",
                     "axes[" + std::to_string(a) + "].values[" + std::to_string(k) + "]", reported, diags);
  }
  for (std::size_t i = 0; i < spec.random.draws.size(); ++i) {
    const DrawSpec& d = spec.random.draws[i];
    const std::string f = "random.draws[" + std::to_string(i) + "]";
    check_override(p.base_text, spec.sets, d.path, format_number(quantile(d.dist, 0.5)), f + ".path", f + ".median",
                   reported, diags);
  }
  if (!spec.seed_path.empty())
    check_override(p.base_text, spec.sets, spec.seed_path, "1", "seed_path", "seed_path", reported, diags);
  // the draws
  if (!spec.random.draws.empty()) {
    const auto u = design_points(spec.random.design, p.n_samples, spec.random.draws.size(), spec.seed);
    p.draw_values.assign(p.n_samples, std::vector<double>(spec.random.draws.size(), 0.0));
    for (std::size_t j = 0; j < p.n_samples; ++j)
      for (std::size_t k = 0; k < spec.random.draws.size(); ++k)
        p.draw_values[j][k] = quantile(spec.random.draws[k].dist, u[j][k]);
  }
  // the columns
  using K = Column::Kind;
  p.columns.push_back(col("task", K::kTask));
  for (std::size_t a = 0; a < spec.axes.size(); ++a) p.columns.push_back(col(spec.axes[a].path, K::kAxis, static_cast<int>(a)));
  for (std::size_t i = 0; i < spec.random.draws.size(); ++i)
    p.columns.push_back(col(spec.random.draws[i].path, K::kDraw, static_cast<int>(i)));
  if (!spec.seed_path.empty()) p.columns.push_back(col("seed", K::kSeed));
  std::vector<std::string> monitor_names;
  bool need_monitor = false;
  for (const std::string& m : spec.metrics) need_monitor |= m.rfind("final.", 0) == 0;
  if (need_monitor) {
    try {
      const Model model = compile(p.base_spec);
      monitor_names = Monitor(model).names();
    } catch (const InputError& e) {
      for (const Diagnostic& x : e.diagnostics().items()) diags.add("base: " + x.field, x.value, x.rule);
      return p;
    }
  }
  const auto& phases = p.base_spec.phases;
  std::set<std::string> names;
  for (std::size_t mi = 0; mi < spec.metrics.size(); ++mi) {
    const std::string& m = spec.metrics[mi];
    const auto add = [&](Column c) {
      if (names.insert(c.name).second) p.columns.push_back(std::move(c));
    };
    const auto per_phase = [&](K kind) {
      for (std::size_t ph = 0; ph < phases.size(); ++ph) add(col(m + "." + phases[ph].name, kind, static_cast<int>(ph)));
    };
    if (m == "status") add(col(m, K::kStatus));
    else if (m == "message") add(col(m, K::kMessage));
    else if (m == "t_end") add(col(m, K::kTEnd));
    else if (m == "t_fail") add(col(m, K::kTFail));
    else if (m == "steps") add(col(m, K::kSteps));
    else if (m == "warnings") add(col(m, K::kWarnings));
    else if (m == "initial_error") per_phase(K::kInitialError);
    else if (m == "final_error") per_phase(K::kFinalError);
    else if (m == "settling_time") per_phase(K::kSettlingTime);
    else if (m == "peak_torque") per_phase(K::kPeakTorque);
    else if (m == "unmodelled") per_phase(K::kUnmodelled);
    else if (m == "certificate") {
      std::vector<CertificateTarget> targets;
      try {
        targets = certificate_targets(p.base_spec);
      } catch (const InputError& e) {
        for (const Diagnostic& x : e.diagnostics().items()) diags.add("base: " + x.field, x.value, x.rule);
      }
      for (const CertificateTarget& t : targets) {
        const std::string stem = "cert." + phases[t.phase_index].name + "." + channel_name(t.channel);
        const int ph = static_cast<int>(t.phase_index);
        add(col(stem + ".printed", K::kCertPrinted, ph, t.channel));
        add(col(stem + ".corrected", K::kCertCorrected, ph, t.channel));
        add(col(stem + ".gamma", K::kCertGamma, ph, t.channel));
        add(col(stem + ".margin", K::kCertMargin, ph, t.channel));
      }
    } else {  // final.<column>
      const std::string column = m.substr(6);
      bool found = false;
      for (const auto& n : monitor_names) found |= n == column;
      if (!found)
        diags.add("metrics[" + std::to_string(mi) + "]", m, "no column '" + column + "' in this scenario's run (timeseries.csv)");
      else
        add(col(m, K::kFinal, 0, 0, column));
    }
  }
  // the fingerprint
  std::uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv1a(h, sweep_text);
  h = fnv1a(h, std::string_view("\0", 1));
  h = fnv1a(h, p.base_text);
  for (const std::string& o : p.overrides(0)) {
    h = fnv1a(h, std::string_view("\0", 1));
    h = fnv1a(h, o);
  }
  static const char* hex = "0123456789abcdef";
  p.fingerprint.assign(16, '0');
  for (int k = 15; k >= 0; --k, h >>= 4) p.fingerprint[static_cast<std::size_t>(k)] = hex[h & 15];
  return p;
}

SweepPlan load_plan(const std::string& sweep_path) {
  Diagnostics d;
  std::string text;
  const SweepSpec s = load_sweep_file(sweep_path, d, &text);
  if (!d.ok()) throw InputError(d);
  SweepPlan p = make_plan(s, text, d);
  if (!d.ok()) throw InputError(d);
  return p;
}

SweepPlan plan_from_text(const std::string& text, const std::string& file_dir, const std::string& stem) {
  Diagnostics d;
  const SweepSpec s = parse_sweep(text, file_dir, stem, d);
  if (!d.ok()) throw InputError(d);
  SweepPlan p = make_plan(s, text, d);
  if (!d.ok()) throw InputError(d);
  return p;
}

}  // namespace tentacle::sweep
