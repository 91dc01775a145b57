// libFuzzer target: the scenario loader + `--set` overrides + validate(), and the round trip
// parse(to_yaml(s)) == s for every valid input (scripts/fuzz.sh builds and runs it).
//
// Input: YAML text; its lines that start with `#set ` (YAML comments, so the text stays a scenario
// file) are also passed as `--set` overrides, in order: `#set phases[0].duration=0.5`.
// A finding is a crash, a sanitizer report, a timeout or an abort below (a broken round trip).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"

namespace {

[[noreturn]] void fail(const char* what, const std::string& detail) {
  std::fprintf(stderr, "scenario_fuzzer: %s\n%s\n", what, detail.c_str());
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> sets;
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    if (text.compare(pos, 5, "#set ") == 0) sets.push_back(text.substr(pos + 5, end - pos - 5));
    pos = end + 1;
  }

  tentacle::Diagnostics diags;
  const tentacle::ScenarioSpec spec = tentacle::parse_scenario(text, sets, diags);
  const tentacle::Diagnostics rules = tentacle::validate(spec);
  for (const auto& d : diags.items())
    if (d.field.empty() || d.rule.empty()) fail("a diagnostic without field or rule", d.to_string());
  if (!diags.ok() || !rules.ok()) return 0;

  // a valid spec: its resolved YAML reads back to the same spec, valid, with no diagnostic
  const std::string resolved = tentacle::to_yaml(spec);
  tentacle::Diagnostics again;
  const tentacle::ScenarioSpec back = tentacle::parse_scenario(resolved, {}, again);
  if (!again.ok()) fail("resolved.yaml does not read back", again.to_string() + "\n" + resolved);
  if (!(back == spec)) fail("parse(to_yaml(s)) != s", resolved + "\n---\n" + tentacle::to_yaml(back));
  if (const auto v = tentacle::validate(back); !v.ok()) fail("the read-back spec is invalid", v.to_string());
  return 0;
}
