#pragma once
// Private helpers shared by the scenario YAML reader, writer and override code (tentacle_io only).

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/scenario/scenario_spec.hpp"

namespace tentacle::yaml_detail {

// The value as it appears in the file: a scalar's text, "null", or a flow rendering of a collection;
// cut after 120 characters ("... (N characters)").
std::string node_text(const YAML::Node& node);

// "unknown key (did you mean 'EI'?)", or "unknown key (known keys: a, b, ...)" when nothing is close.
std::string unknown_key_rule(std::string_view key, const std::vector<std::string>& known);

// The key tree of a scenario file, built from spec_fields.hpp: which keys exist at each level and
// whether each is a leaf value, a nested map (section) or a list of maps (phases).
struct Schema {
  enum class Kind { kLeaf, kSection, kList };
  struct Entry {
    std::string key;
    Kind kind;
    std::shared_ptr<const Schema> sub;  // kSection: its keys; kList: the keys of one element
  };
  std::vector<Entry> entries;
  [[nodiscard]] const Entry* find(std::string_view key) const;
  [[nodiscard]] std::vector<std::string> keys() const;
};
const Schema& scenario_schema();

// base with over merged on top, for the keys of `schema` only (other keys are dropped: the caller
// reports them on the originals); nested sections merge recursively, anything else in over
// replaces. Non-map (or undefined) arguments count as empty maps. Leaves are shared with the inputs
// (not cloned), so the cost is a fixed number of lookups per schema key, whatever the input holds.
YAML::Node merge_maps(const YAML::Node& base, const YAML::Node& over, const Schema& schema);

// Applies `path=value` overrides to the tree (creating a map root if needed); problems to diags.
void apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides, Diagnostics& diags);

// Reads a parsed tree into a spec (defaults for what is absent); problems to diags.
ScenarioSpec read_spec(const YAML::Node& root, Diagnostics& diags);

}  // namespace tentacle::yaml_detail
