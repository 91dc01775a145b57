#include "tentacle/sweep/sweep_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace tentacle::sweep {
namespace {

namespace fs = std::filesystem;

std::string text_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool read_number(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(out);
}

// an integer-valued number written without a fractional part: as an integer, else shortest round trip
std::string value_text(double v) { return format_number(v); }

bool is_metric(const std::string& m) {
  static const std::set<std::string> known = {"status", "message", "t_end", "t_fail", "steps", "warnings",
                                              "initial_error", "final_error", "settling_time", "peak_torque",
                                              "unmodelled", "certificate"};
  if (known.count(m) != 0) return true;
  return m.size() > 6 && m.compare(0, 6, "final.") == 0;
}

// a list of exactly three numbers at key (linspace, logspace, range)
bool triple(const YAML::Node& n, const std::string& field, Diagnostics& diags, double (&v)[3]) {
  if (!n.IsSequence() || n.size() != 3) {
    diags.add(field, text_of(n), "must be a list of three numbers");
    return false;
  }
  for (std::size_t k = 0; k < 3; ++k)
    if (!read_number(n[k], v[k])) {
      diags.add(field, text_of(n), "must be a list of three numbers");
      return false;
    }
  return true;
}

void check_keys(const YAML::Node& map, const std::string& prefix, const std::set<std::string>& allowed,
                Diagnostics& diags) {
  for (const auto& kv : map) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : text_of(kv.first);
    if (allowed.count(key) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      diags.add(prefix.empty() ? key : prefix + "." + key, "", "unknown key (known: " + list + ")");
    }
  }
}

AxisSpec read_axis(const YAML::Node& n, const std::string& f, Diagnostics& diags) {
  AxisSpec a;
  if (!n.IsMap()) {
    diags.add(f, text_of(n), "must be a map {path, values | linspace | logspace | range}");
    return a;
  }
  check_keys(n, f, {"path", "values", "linspace", "logspace", "range"}, diags);
  if (!n["path"] || !n["path"].IsScalar() || n["path"].Scalar().empty())
    diags.add(f + ".path", "", "is required (a scenario path, as --set takes it)");
  else
    a.path = n["path"].Scalar();
  int given = 0;
  for (const char* k : {"values", "linspace", "logspace", "range"})
    if (n[k]) {
      ++given;
      a.source = k;
    }
  if (given != 1) {
    diags.add(f, "", given == 0 ? "needs one of values, linspace, logspace, range"
                                : "takes only one of values, linspace, logspace, range");
    return a;
  }
  const std::string vf = f + "." + a.source;
  const YAML::Node v = n[a.source];
  if (a.source == "values") {
    if (!v.IsSequence() || v.size() == 0) {
      diags.add(vf, text_of(v), "must be a non-empty list");
      return a;
    }
    for (const auto& x : v) a.values.push_back(text_of(x));
    return a;
  }
  double t[3];
  if (!triple(v, vf, diags, t)) return a;
  if (a.source == "range") {
    const double start = t[0], stop = t[1], step = t[2];
    if (step == 0.0 || (stop - start) * step < 0.0) {
      diags.add(vf, text_of(v), "step must be nonzero and go from start towards stop");
      return a;
    }
    const double n_steps = std::floor((stop - start) / step * (1.0 + 1e-12) + 1e-9);
    if (n_steps > 1.0e6) {
      diags.add(vf, text_of(v), "more than a million values");
      return a;
    }
    for (long k = 0; k <= static_cast<long>(n_steps); ++k) a.values.push_back(value_text(start + static_cast<double>(k) * step));
    return a;
  }
  const double count = t[2];
  if (count < 1.0 || count != std::floor(count) || count > 1.0e6) {
    diags.add(vf, text_of(v), "its count (third number) must be an integer from 1 to 10^6");
    return a;
  }
  const long nv = static_cast<long>(count);
  for (long k = 0; k < nv; ++k) {
    const double s = nv == 1 ? t[0] : t[0] + (t[1] - t[0]) * static_cast<double>(k) / static_cast<double>(nv - 1);
    const double x = k == nv - 1 && nv > 1 ? t[1] : s;  // the end exactly
    a.values.push_back(value_text(a.source == "logspace" ? std::pow(10.0, x) : x));
  }
  return a;
}

DrawSpec read_draw(const YAML::Node& n, const std::string& f, Diagnostics& diags) {
  DrawSpec d;
  if (!n.IsMap()) {
    diags.add(f, text_of(n), "must be a map {path, dist, parameters}");
    return d;
  }
  if (!n["path"] || !n["path"].IsScalar() || n["path"].Scalar().empty())
    diags.add(f + ".path", "", "is required (a scenario path, as --set takes it)");
  else
    d.path = n["path"].Scalar();
  if (!n["dist"] || !n["dist"].IsScalar()) {
    diags.add(f + ".dist", "", "is required: uniform, normal, lognormal, truncated_normal, log_uniform");
    return d;
  }
  if (!parse_distribution(n["dist"].Scalar(), d.dist.kind)) {
    diags.add(f + ".dist", n["dist"].Scalar(), "must be one of uniform, normal, lognormal, truncated_normal, log_uniform");
    return d;
  }
  std::vector<std::pair<const char*, double*>> params;
  Distribution& x = d.dist;
  switch (x.kind) {
    case DistributionKind::kUniform:
    case DistributionKind::kLogUniform: params = {{"low", &x.low}, {"high", &x.high}}; break;
    case DistributionKind::kNormal: params = {{"mean", &x.mean}, {"std", &x.std}}; break;
    case DistributionKind::kLognormal: params = {{"median", &x.median}, {"sigma", &x.sigma}}; break;
    case DistributionKind::kTruncatedNormal:
      params = {{"mean", &x.mean}, {"std", &x.std}, {"low", &x.low}, {"high", &x.high}};
      break;
  }
  std::set<std::string> allowed = {"path", "dist"};
  for (const auto& [k, p] : params) allowed.insert(k);
  check_keys(n, f, allowed, diags);
  bool all = true;
  for (const auto& [k, p] : params) {
    if (!n[k]) {
      diags.add(f + "." + k, "", std::string("is required for dist ") + std::string(to_string(x.kind)));
      all = false;
    } else if (!read_number(n[k], *p)) {
      diags.add(f + "." + k, text_of(n[k]), "must be a finite number");
      all = false;
    }
  }
  if (all) validate_distribution(x, f, diags);
  return d;
}

}  // namespace

const std::vector<std::string>& default_metrics() {
  static const std::vector<std::string> m = {"status", "t_fail", "final_error", "settling_time", "peak_torque"};
  return m;
}

SweepSpec parse_sweep(const std::string& text, const std::string& file_dir, const std::string& stem,
                      Diagnostics& diags) {
  SweepSpec s;
  s.name = stem;
  s.metrics = default_metrics();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    diags.add("yaml", "", "syntax error at line " + std::to_string(e.mark.line + 1) + ", column " +
                              std::to_string(e.mark.column + 1) + ": " + e.msg);
    return s;
  }
  if (!root.IsMap()) {
    diags.add("sweep", "", "must be a map (name, base, set, axes, combine, random, seed, seed_path, metrics)");
    return s;
  }
  check_keys(root, "", {"name", "base", "set", "axes", "combine", "random", "seed", "seed_path", "metrics"}, diags);
  try {
    if (root["name"]) s.name = text_of(root["name"]);
    if (root["base"]) {
      s.base = text_of(root["base"]);
      const fs::path b(s.base);
      s.base_path = b.is_absolute() || file_dir.empty() ? b.string() : (fs::path(file_dir) / b).lexically_normal().string();
    }
    if (const YAML::Node set = root["set"]) {
      if (!set.IsMap()) {
        diags.add("set", text_of(set), "must be a map of path: value (the --set overrides of every task)");
      } else {
        for (const auto& kv : set) s.sets.push_back(text_of(kv.first) + "=" + text_of(kv.second));
      }
    }
    if (const YAML::Node axes = root["axes"]) {
      if (!axes.IsSequence()) {
        diags.add("axes", text_of(axes), "must be a list of axes");
      } else {
        for (std::size_t i = 0; i < axes.size(); ++i)
          s.axes.push_back(read_axis(axes[i], "axes[" + std::to_string(i) + "]", diags));
      }
    }
    if (const YAML::Node c = root["combine"]) {
      const std::string v = text_of(c);
      if (v == "cross") s.combine = Combine::kCross;
      else if (v == "zip") s.combine = Combine::kZip;
      else diags.add("combine", v, "must be one of cross, zip");
    }
    if (s.combine == Combine::kZip && !s.axes.empty()) {
      for (std::size_t i = 1; i < s.axes.size(); ++i)
        if (!s.axes[i].values.empty() && !s.axes[0].values.empty() && s.axes[i].values.size() != s.axes[0].values.size())
          diags.add("axes[" + std::to_string(i) + "]", std::to_string(s.axes[i].values.size()) + " values",
                    "combine: zip needs axes of one length (axes[0] has " + std::to_string(s.axes[0].values.size()) + ")");
    }
    if (const YAML::Node r = root["random"]) {
      if (!r.IsMap()) {
        diags.add("random", text_of(r), "must be a map {samples, design, draws}");
      } else {
        check_keys(r, "random", {"samples", "design", "draws"}, diags);
        if (const YAML::Node n = r["samples"]) {
          double v = 0;
          if (!read_number(n, v) || v < 0 || v != std::floor(v) || v > 1.0e7)
            diags.add("random.samples", text_of(n), "must be an integer from 0 to 10^7");
          else
            s.random.samples = static_cast<std::size_t>(v);
        }
        if (const YAML::Node d = r["design"]) {
          if (!parse_design(text_of(d), s.random.design))
            diags.add("random.design", text_of(d), "must be one of random, latin_hypercube, sobol");
        }
        if (const YAML::Node dr = r["draws"]) {
          if (!dr.IsSequence())
            diags.add("random.draws", text_of(dr), "must be a list of draws");
          else
            for (std::size_t i = 0; i < dr.size(); ++i)
              s.random.draws.push_back(read_draw(dr[i], "random.draws[" + std::to_string(i) + "]", diags));
        }
        if (s.random.samples > 0 && s.random.draws.empty())
          diags.add("random.samples", std::to_string(s.random.samples), "needs random.draws (what to draw)");
        if (s.random.samples == 0 && !s.random.draws.empty())
          diags.add("random.samples", "0", "must be >= 1 with random.draws");
        if (s.random.design == Design::kSobol && s.random.draws.size() > 3667)
          diags.add("random.draws", std::to_string(s.random.draws.size()) + " draws", "sobol takes at most 3667");
      }
    }
    if (const YAML::Node sd = root["seed"]) {
      try {
        s.seed = sd.as<std::uint64_t>();
        if (text_of(sd).find('-') != std::string::npos) throw YAML::Exception(YAML::Mark(), "negative");
      } catch (const YAML::Exception&) {
        diags.add("seed", text_of(sd), "must be an unsigned integer");
      }
    }
    if (const YAML::Node sp = root["seed_path"]) s.seed_path = sp.IsNull() ? "" : text_of(sp);
    if (const YAML::Node m = root["metrics"]) {
      if (!m.IsSequence() || m.size() == 0) {
        diags.add("metrics", text_of(m), "must be a non-empty list");
      } else {
        s.metrics.clear();
        for (std::size_t i = 0; i < m.size(); ++i) {
          const std::string name = text_of(m[i]);
          if (!is_metric(name))
            diags.add("metrics[" + std::to_string(i) + "]", name,
                      "unknown metric (status, message, t_end, t_fail, steps, warnings, initial_error, final_error, "
                      "settling_time, peak_torque, unmodelled, certificate, final.<column>)");
          else
            s.metrics.push_back(name);
        }
      }
    }
  } catch (const YAML::Exception& e) {
    diags.add("sweep", "", std::string("cannot be read: ") + e.what());
  }
  if (s.axes.empty() && s.random.samples == 0 && diags.ok())
    diags.add("sweep", "", "has no task: give axes or random draws");
  // a path swept twice: the later would silently win
  std::set<std::string> seen;
  const auto once = [&](const std::string& path, const std::string& field) {
    if (path.empty()) return;
    if (!seen.insert(path).second) diags.add(field, path, "this path is already swept (by an axis or a draw)");
  };
  for (std::size_t i = 0; i < s.axes.size(); ++i) once(s.axes[i].path, "axes[" + std::to_string(i) + "].path");
  for (std::size_t i = 0; i < s.random.draws.size(); ++i)
    once(s.random.draws[i].path, "random.draws[" + std::to_string(i) + "].path");
  if (!s.seed_path.empty() && seen.count(s.seed_path) != 0)
    diags.add("seed_path", s.seed_path, "is also swept: set seed_path: \"\" to sweep the seed yourself");
  return s;
}

SweepSpec load_sweep_file(const std::string& path, Diagnostics& diags, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    diags.add(path, "", "cannot read the sweep file");
    SweepSpec s;
    s.metrics = default_metrics();
    return s;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string t = ss.str();
  if (text != nullptr) *text = t;
  const fs::path p(path);
  return parse_sweep(t, p.parent_path().string(), p.stem().string(), diags);
}

}  // namespace tentacle::sweep
