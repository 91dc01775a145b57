// The resolved scenario as YAML: one visitor of spec_fields.hpp over a yaml-cpp emitter.
#include <cmath>
#include <string_view>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/scenario/spec_fields.hpp"
#include "yaml_detail.hpp"

namespace tentacle {
namespace {

// Shortest round-trip text, spelled so that every YAML reader takes it as a float: YAML 1.1 readers
// (PyYAML) need a '.' in the mantissa and a signed exponent, so 4e-04 is written 4.0e-04 and 96 as
// 96.0 (to_chars always signs the exponent). Non-finite values in YAML's spelling (the reader rejects them).
std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  std::string t = format_number(x);
  if (t.find('.') != std::string::npos) return t;
  const std::size_t e = t.find('e');
  if (e == std::string::npos) return t + ".0";
  return t.insert(e, ".0");
}

// Enum names that a YAML 1.1 reader would take as a bool or null if written plain (`gravity: off`
// reads as False in PyYAML): written quoted, which every reader (ours too) reads as the string.
bool needs_quotes(std::string_view word) {
  static constexpr std::string_view special[] = {
      "y", "Y", "yes", "Yes", "YES", "n", "N", "no", "No", "NO", "true", "True", "TRUE", "false", "False",
      "FALSE", "on", "On", "ON", "off", "Off", "OFF", "null", "Null", "NULL", "~", ""};
  for (std::string_view w : special)
    if (w == word) return true;
  return false;
}

class Writer {
 public:
  explicit Writer(YAML::Emitter& e) : e_(e) {}

  void value(std::string_view key, double x) { key_(key) << yaml_number(x); }
  void value(std::string_view key, int x) { key_(key) << std::to_string(x); }
  void value(std::string_view key, unsigned long long x) { key_(key) << std::to_string(x); }
  void value(std::string_view key, bool x) { key_(key) << std::string(x ? "true" : "false"); }
  void value(std::string_view key, const std::string& x) { key_(key) << YAML::DoubleQuoted << x; }
  template <NamedEnum E>
  void value(std::string_view key, E x) {
    const std::string name(enum_name(x));
    if (needs_quotes(name))
      key_(key) << YAML::DoubleQuoted << name;
    else
      key_(key) << name;
  }
  void value(std::string_view key, const Channels& x) { flow_list(key, x); }
  void value(std::string_view key, const std::vector<double>& x) { flow_list(key, x); }
  void value(std::string_view key, const std::vector<int>& x) {
    key_(key) << YAML::Flow << YAML::BeginSeq;
    for (int v : x) e_ << std::to_string(v);
    e_ << YAML::EndSeq;
  }

  template <class S>
  void section(std::string_view key, const S& sub) {
    key_(key) << YAML::Block << YAML::BeginMap;
    describe(*this, sub);
    e_ << YAML::EndMap;
  }

  template <class S>
  void list(std::string_view key, const std::vector<S>& items) {
    key_(key) << YAML::Block << YAML::BeginSeq;
    for (const S& item : items) {
      e_ << YAML::Block << YAML::BeginMap;
      describe(*this, item);
      e_ << YAML::EndMap;
    }
    e_ << YAML::EndSeq;
  }

 private:
  YAML::Emitter& key_(std::string_view key) { return e_ << YAML::Key << std::string(key) << YAML::Value; }

  template <class C>
  void flow_list(std::string_view key, const C& values) {
    key_(key) << YAML::Flow << YAML::BeginSeq;
    for (double v : values) e_ << yaml_number(v);
    e_ << YAML::EndSeq;
  }

  YAML::Emitter& e_;
};

}  // namespace

std::string to_yaml(const ScenarioSpec& spec) {
  YAML::Emitter e;
  e.SetIndent(2);
  e << YAML::Block << YAML::BeginMap;
  Writer w(e);
  describe(w, spec);
  e << YAML::EndMap;
  return std::string("# Resolved scenario: every field with its value (defaults filled in); each phase\n"
                     "# carries its full controller (the scenario-level controller with the phase's keys merged).\n") +
         e.c_str() + "\n";
}

}  // namespace tentacle
