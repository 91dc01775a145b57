// Entry points of the scenario YAML layer: text or file -> tree -> overrides -> spec.
#include "tentacle/io/scenario_yaml.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "yaml_detail.hpp"

namespace tentacle {

namespace {

// Records where each document starts; everything else is ignored (a first pass that builds nothing).
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

std::string syntax_error(const YAML::Mark& mark, const std::string& what) {
  return "syntax error at line " + std::to_string(mark.line + 1) + ", column " + std::to_string(mark.column + 1) +
         ": " + what;
}

constexpr std::size_t kMaxDocuments = 100;  // counted, to name how many; a scenario holds one

}  // namespace

// Debian's yaml-cpp 0.7 loops forever in LoadAll on a lone `,` and similar inputs (upstream issue 1040,
// fixed after 0.8): HandleNextDocument returns true for a token that no node rule consumes, without
// consuming it, and LoadAll collects null documents until memory runs out. So the documents are
// counted in a first pass over the event parser, stopping when a document starts where the previous
// one did (no progress: a syntax error at that token) or at kMaxDocuments; then the first document
// is built by YAML::Load, which handles one document only and cannot loop.
ScenarioSpec parse_scenario(const std::string& yaml_text, const std::vector<std::string>& overrides,
                            Diagnostics& diags) {
  YAML::Node root;
  auto defaults = [] {
    Diagnostics none;
    return yaml_detail::read_spec(YAML::Node(), none);  // the defaults, with the implicit phase
  };
  try {
    std::istringstream stream(yaml_text);
    YAML::Parser parser(stream);
    DocumentStarts docs;
    while (docs.starts.size() <= kMaxDocuments && parser.HandleNextDocument(docs)) {
      const std::size_t n = docs.starts.size();
      if (n >= 2 && docs.starts[n - 1].pos == docs.starts[n - 2].pos) {
        diags.add("yaml", "", syntax_error(docs.starts[n - 1], "unexpected token (it starts no value)"));
        return defaults();
      }
    }
    const std::size_t n = docs.starts.size();
    if (n > 1)
      diags.add("yaml", "",
                "a scenario file holds one document, found " +
                    (n > kMaxDocuments ? "more than " + std::to_string(kMaxDocuments) : std::to_string(n)) +
                    " (only the first is read)");
    if (n >= 1) root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& ex) {  // ParserException and the rest carry the position
    diags.add("yaml", "", syntax_error(ex.mark, ex.msg));
    return defaults();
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
