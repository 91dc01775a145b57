// Entry points of the scenario YAML layer: text or file -> tree -> overrides -> spec.
#include "tentacle/io/scenario_yaml.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "yaml_detail.hpp"

namespace tentacle {

ScenarioSpec parse_scenario(const std::string& yaml_text, const std::vector<std::string>& overrides,
                            Diagnostics& diags) {
  YAML::Node root;
  try {
    const std::vector<YAML::Node> docs = YAML::LoadAll(yaml_text);
    if (docs.size() > 1)
      diags.add("yaml", "", "a scenario file holds one document, found " + std::to_string(docs.size()) +
                                " (only the first is read)");
    if (!docs.empty()) root = docs.front();
  } catch (const YAML::Exception& ex) {  // ParserException and the rest carry the position
    diags.add("yaml", "",
              "syntax error at line " + std::to_string(ex.mark.line + 1) + ", column " +
                  std::to_string(ex.mark.column + 1) + ": " + ex.msg);
    Diagnostics none;
    return yaml_detail::read_spec(YAML::Node(), none);  // the defaults, with the implicit phase
  }
  yaml_detail::apply_overrides(root, overrides, diags);
  return yaml_detail::read_spec(root, diags);
}

ScenarioSpec load_scenario_file(const std::string& path, const std::vector<std::string>& overrides,
                                Diagnostics& diags) {
  std::error_code ec;
  std::ifstream in;
  if (!std::filesystem::is_directory(path, ec)) in.open(path, std::ios::binary);
  std::ostringstream text;
  if (in.is_open()) text << in.rdbuf();
  if (!in.is_open() || in.bad()) {
    diags.add(path, "", "cannot read the scenario file");
    Diagnostics none;
    return yaml_detail::read_spec(YAML::Node(), none);
  }
  return parse_scenario(text.str(), overrides, diags);
}

}  // namespace tentacle
