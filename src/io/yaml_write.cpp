// The resolved scenario as YAML: one visitor of spec_fields.hpp over a yaml-cpp emitter.
#include <cmath>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/scenario/spec_fields.hpp"
#include "yaml_detail.hpp"

namespace tentacle {
namespace {

// Shortest round-trip text; non-finite values in YAML's spelling (the reader rejects them).
std::string yaml_number(double x) {
  if (std::isnan(x)) return ".nan";
  if (std::isinf(x)) return x > 0 ? ".inf" : "-.inf";
  return format_number(x);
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
    key_(key) << std::string(enum_name(x));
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
