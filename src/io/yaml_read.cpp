// Reading a YAML tree into a ScenarioSpec: one visitor of spec_fields.hpp, leaf parsers per type.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <type_traits>

#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/scenario/spec_fields.hpp"
#include "yaml_detail.hpp"

namespace tentacle::yaml_detail {
namespace {

// ---- scalar text -> number (decimal only; YAML's .inf/.nan spellings recognised) ----

std::optional<double> parse_double(const std::string& text) {
  static const std::set<std::string> inf{".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"};
  static const std::set<std::string> ninf{"-.inf", "-.Inf", "-.INF"};
  static const std::set<std::string> nan{".nan", ".NaN", ".NAN"};
  if (inf.count(text)) return std::numeric_limits<double>::infinity();
  if (ninf.count(text)) return -std::numeric_limits<double>::infinity();
  if (nan.count(text)) return std::numeric_limits<double>::quiet_NaN();
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  double x = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (ec != std::errc() || end != t.data() + t.size() || t.empty()) return std::nullopt;
  return x;
}

template <class I>
std::optional<I> parse_integer(const std::string& text) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  I x{};
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (ec != std::errc() || end != t.data() + t.size() || t.empty()) return std::nullopt;
  return x;
}

// ---- one leaf: each returns false (after reporting) when the node is rejected ----

// A quoted scalar ("1.5", 'true') is a string in YAML, whatever its text: never a number or a bool.
bool quoted(const YAML::Node& n) { return n.IsScalar() && n.Tag() == "!"; }

bool reject_quoted(const YAML::Node& n, const std::string& path, const char* what, Diagnostics& d) {
  d.add(path, "\"" + node_text(n) + "\"", std::string("must be ") + what + " (a quoted value is a string)");
  return false;
}

bool read_leaf(const YAML::Node& n, const std::string& path, double& x, Diagnostics& d) {
  if (quoted(n)) return reject_quoted(n, path, "a number", d);
  const auto v = n.IsScalar() ? parse_double(n.Scalar()) : std::nullopt;
  if (!v) return d.add(path, node_text(n), "must be a number"), false;
  if (!std::isfinite(*v)) return d.add(path, node_text(n), "must be finite"), false;
  x = *v;
  return true;
}

bool read_leaf(const YAML::Node& n, const std::string& path, int& x, Diagnostics& d) {
  if (quoted(n)) return reject_quoted(n, path, "an integer", d);
  const auto v = n.IsScalar() ? parse_integer<int>(n.Scalar()) : std::nullopt;
  if (!v) return d.add(path, node_text(n), "must be an integer"), false;
  x = *v;
  return true;
}

bool read_leaf(const YAML::Node& n, const std::string& path, unsigned long long& x, Diagnostics& d) {
  if (quoted(n)) return reject_quoted(n, path, "an unsigned integer", d);
  const auto v = n.IsScalar() ? parse_integer<unsigned long long>(n.Scalar()) : std::nullopt;
  if (!v) return d.add(path, node_text(n), "must be an unsigned integer"), false;
  x = *v;
  return true;
}

bool read_leaf(const YAML::Node& n, const std::string& path, bool& x, Diagnostics& d) {
  static const std::set<std::string> yes{"true", "True", "TRUE"}, no{"false", "False", "FALSE"};
  if (quoted(n)) return reject_quoted(n, path, "true or false", d);
  if (n.IsScalar() && yes.count(n.Scalar())) return x = true, true;
  if (n.IsScalar() && no.count(n.Scalar())) return x = false, true;
  return d.add(path, node_text(n), "must be true or false"), false;
}

bool read_leaf(const YAML::Node& n, const std::string& path, std::string& x, Diagnostics& d) {
  if (!n.IsScalar()) return d.add(path, node_text(n), "must be a string"), false;
  x = n.Scalar();
  return true;
}

template <NamedEnum E>
bool read_leaf(const YAML::Node& n, const std::string& path, E& x, Diagnostics& d) {
  const auto v = n.IsScalar() ? enum_from_name<E>(n.Scalar()) : std::nullopt;
  if (!v) return d.add(path, node_text(n), "must be one of " + enum_choices<E>()), false;
  x = *v;
  return true;
}

// A list of numbers; element problems are named path[i]. The list is kept only if all are good.
template <class T>
bool read_leaf(const YAML::Node& n, const std::string& path, std::vector<T>& x, Diagnostics& d) {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, int>);
  if (!n.IsSequence()) {
    d.add(path, node_text(n), std::is_same_v<T, int> ? "must be a list of integers" : "must be a list of numbers");
    return false;
  }
  std::vector<T> out(n.size());
  bool ok = true;
  for (std::size_t i = 0; i < n.size(); ++i) ok &= read_leaf(n[i], path + "[" + std::to_string(i) + "]", out[i], d);
  if (ok) x = std::move(out);
  return ok;
}

// Channels: [theta, q], or one number for both.
bool read_leaf(const YAML::Node& n, const std::string& path, Channels& x, Diagnostics& d) {
  if (n.IsScalar() && (quoted(n) || parse_double(n.Scalar()))) {
    double v = 0.0;
    if (!read_leaf(n, path, v, d)) return false;  // non-finite
    x = {v, v};
    return true;
  }
  if (!n.IsSequence() || n.size() != 2)
    return d.add(path, node_text(n), "must be a number or a 2-list [theta, q]"), false;
  Channels out{};
  const bool ok0 = read_leaf(n[0], path + "[0]", out[0], d);
  const bool ok1 = read_leaf(n[1], path + "[1]", out[1], d);
  if (ok0 && ok1) x = out;
  return ok0 && ok1;
}

// ---- the visitor: reads one map; unknown and duplicate keys are reported by finish() ----

class Reader {
 public:
  // controller_base: in a phase map, the scenario-level controller node its `controller` merges onto.
  Reader(const YAML::Node& map, std::string prefix, Diagnostics& d, const YAML::Node* controller_base = nullptr)
      : map_(map), prefix_(std::move(prefix)), d_(d), controller_base_(controller_base) {}

  template <class T>
  void value(std::string_view key, T& x) {
    if (const YAML::Node n = take(key); n) read_leaf(n, path(key), x, d_);
  }

  template <class S>
  void section(std::string_view key, S& sub) {
    const YAML::Node n = take(key);
    if constexpr (std::is_same_v<S, ControllerSpec>) {
      if (controller_base_ != nullptr) return phase_controller(key, n, sub);
    }
    if (n) read_map(n, path(key), sub, d_);
  }

  // A list of structs; phases merge the scenario-level controller into each item, other lists do not.
  template <class S>
  void list(std::string_view key, std::vector<S>& items) {
    constexpr bool phases = std::is_same_v<S, PhaseSpec>;
    const YAML::Node n = take(key);
    if (!n) return;
    if (!n.IsSequence()) return d_.add(path(key), node_text(n), phases ? "must be a list of phase maps" : "must be a list of maps");
    // phases: the scenario-level controller, restricted to its schema keys once (linear however many phases)
    YAML::Node base(YAML::NodeType::Undefined);
    if constexpr (phases) {
      const Schema& schema = *scenario_schema().find("controller")->sub;
      base = merge_maps(map_["controller"], YAML::Node(YAML::NodeType::Undefined), schema);
    }
    items.assign(n.size(), S{});
    for (std::size_t i = 0; i < n.size(); ++i)
      read_map(n[i], path(key) + "[" + std::to_string(i) + "]", items[i], d_, phases ? &base : nullptr);
  }

  // A removed key (spec_fields.hpp retired()): present is an error naming its replacement.
  void retired(std::string_view key, std::string_view use) {
    if (const YAML::Node n = take(key); n) d_.add(path(key), node_text(n), "was removed: use " + std::string(use));
  }

  // Reads `node` (a map, or null for "all defaults") into `s` under the dotted `path`.
  template <class S>
  static void read_map(const YAML::Node& node, const std::string& path, S& s, Diagnostics& d,
                       const YAML::Node* controller_base = nullptr) {
    if (node.IsNull() && controller_base == nullptr) return;
    if (!node.IsMap() && !node.IsNull()) return d.add(path, node_text(node), "must be a map");
    Reader r(node, path, d, controller_base);
    describe(r, s);
    r.finish();
  }

 private:
  std::string path(std::string_view key) const {
    return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key);
  }

  // The node under `key` (undefined if absent); records the key as known.
  YAML::Node take(std::string_view key) {
    known_.emplace_back(key);
    if (!map_.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    return map_[std::string(key)];
  }

  // A phase's controller: its own keys are checked under phases[i].controller, then the merged map
  // (scenario-level keys with these on top) is read; problems of inherited keys were reported once
  // at the scenario level, so that read reports nothing.
  void phase_controller(std::string_view key, const YAML::Node& over, ControllerSpec& c) {
    if (over) {
      ControllerSpec scratch;
      read_map(over, path(key), scratch, d_);
    }
    const Schema& schema = *scenario_schema().find("controller")->sub;
    const YAML::Node merged = merge_maps(*controller_base_, over ? over : YAML::Node(), schema);
    Diagnostics inherited;
    read_map(merged, "controller", c, inherited);
  }

  void finish() {
    if (!map_.IsMap()) return;
    std::set<std::string> seen;
    for (const auto& kv : map_) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : node_text(kv.first);
      const std::string field = path(key.empty() ? "\"\"" : key);  // an empty key still names a field
      if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
        d_.add(field, "", unknown_key_rule(key, known_));
      } else if (!seen.insert(key).second) {
        d_.add(field, "", "duplicate key (only the first value is read)");
      }
    }
  }

  const YAML::Node& map_;
  std::string prefix_;
  Diagnostics& d_;
  const YAML::Node* controller_base_;
  std::vector<std::string> known_;
};

}  // namespace

ScenarioSpec read_spec(const YAML::Node& root, Diagnostics& diags) {
  ScenarioSpec spec;
  if (!root.IsMap() && !root.IsNull())  // one message; the spec keeps its defaults (and the implicit phase)
    diags.add("yaml", "", "the document must be a map of sections (plant, controller, phases, ...)");
  else
    Reader::read_map(root, "", spec, diags);
  if (!root.IsMap() || !root["phases"]) {
    PhaseSpec main;
    main.name = "main";
    main.controller = spec.controller;
    spec.phases = {main};
  }
  return spec;
}

}  // namespace tentacle::yaml_detail
