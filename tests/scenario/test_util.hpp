#pragma once
// Helpers shared by the scenario tests.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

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

// The file names of the malformed-scenario corpus tests/data/bad/*.yaml, sorted.
inline std::vector<std::string> bad_corpus_files() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(source_path("tests/data/bad")))
    if (e.path().extension() == ".yaml") names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The diagnostic lines a corpus file promises, from its `# expect: <line>` comments.
inline std::vector<std::string> expect_lines(const std::string& text) {
  const std::string tag = "# expect: ";
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(tag, 0) == 0) out.push_back(line.substr(tag.size()));
  return out;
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
