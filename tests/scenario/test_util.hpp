#pragma once
// Helpers shared by the scenario tests.

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::test {

inline std::string source_path(const std::string& rel) { return std::string(TENTACLE_SOURCE_DIR) + "/" + rel; }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A valid-looking spec: the defaults plus one phase (ScenarioSpec{} itself has no phase).
inline ScenarioSpec base_spec() {
  ScenarioSpec s;
  PhaseSpec p;
  p.name = "main";
  s.phases = {p};
  return s;
}

}  // namespace tentacle::test
