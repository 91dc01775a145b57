// `--set path=value` overrides, applied to the YAML tree before it is read. Paths are checked
// against the key tree of spec_fields.hpp, so a typo is reported with the nearest key.
#include <cctype>
#include <limits>
#include <optional>

#include "yaml_detail.hpp"

namespace tentacle::yaml_detail {
namespace {

struct Segment {
  std::string key;
  std::optional<std::size_t> index;  // phases[1] -> 1; an index too large for size_t saturates to SIZE_MAX
  std::string index_text;            // the digits as given
};

std::string trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return std::string(s);
}

// "a.b[2].c" -> {a}, {b, 2}, {c}; nullopt when malformed.
std::optional<std::vector<Segment>> parse_path(const std::string& path) {
  std::vector<Segment> out;
  std::size_t i = 0;
  while (true) {
    Segment seg;
    while (i < path.size() && (std::isalnum(static_cast<unsigned char>(path[i])) || path[i] == '_'))
      seg.key += path[i++];
    if (seg.key.empty()) return std::nullopt;
    if (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return std::nullopt;
      std::size_t idx = 0;
      constexpr std::size_t kMax = std::numeric_limits<std::size_t>::max();
      for (std::size_t k = i + 1; k < close; ++k) {
        if (!std::isdigit(static_cast<unsigned char>(path[k]))) return std::nullopt;
        const auto digit = static_cast<std::size_t>(path[k] - '0');
        idx = idx > (kMax - digit) / 10 ? kMax : idx * 10 + digit;  // saturates: out of range, never a wrap
      }
      seg.index = idx;
      seg.index_text = path.substr(i + 1, close - i - 1);
      i = close + 1;
    }
    out.push_back(std::move(seg));
    if (i == path.size()) return out;
    if (path[i] != '.') return std::nullopt;
    ++i;
  }
}

YAML::Node implicit_phases() {
  YAML::Node main(YAML::NodeType::Map);
  main["name"] = "main";
  YAML::Node list(YAML::NodeType::Sequence);
  list.push_back(main);
  return list;
}

void apply_one(YAML::Node& root, const std::string& text, Diagnostics& d) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) return d.add("--set " + text, "", "malformed override (expected path=value)");
  const std::string path = trim(std::string_view(text).substr(0, eq));
  const std::string value_text = trim(std::string_view(text).substr(eq + 1));
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& ex) {
    return d.add("--set " + path, value_text, "the value is not valid YAML (" + ex.msg + ")");
  }
  const auto segments = parse_path(path);
  if (!segments) return d.add("--set " + path, "", "malformed path (expected keys joined by '.', indices as [i])");
  if (root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) return;  // read_spec reports the document itself

  const Schema* schema = &scenario_schema();
  YAML::Node cur = root;
  std::string here;
  for (std::size_t i = 0; i < segments->size(); ++i) {
    const Segment& seg = (*segments)[i];
    const bool last = i + 1 == segments->size();
    const Schema::Entry* entry = schema->find(seg.key);
    if (!here.empty()) here += '.';
    here += seg.key;
    if (entry == nullptr) return d.add("--set " + here, "", unknown_key_rule(seg.key, schema->keys()));
    if (seg.index) {
      if (entry->kind != Schema::Kind::kList) return d.add("--set " + here, "", "is not a list: it takes no index");
      if (!cur[seg.key].IsDefined() && seg.key == "phases") cur[seg.key] = implicit_phases();
      YAML::Node list = cur[seg.key];
      if (!list.IsSequence()) return d.add("--set " + here, node_text(list), "is not a list in the scenario");
      const std::size_t n = list.size();
      here += '[';
      here += seg.index_text;
      here += ']';
      if (*seg.index >= n)
        return d.add("--set " + here, "",
                     "index out of range (the scenario has " + std::to_string(n) + (n == 1 ? " entry)" : " entries)"));
      if (last) return void(list[*seg.index] = value);
      if (list[*seg.index].IsNull()) list[*seg.index] = YAML::Node(YAML::NodeType::Map);
      if (!list[*seg.index].IsMap()) return d.add("--set " + here, node_text(list[*seg.index]), "is not a map");
      cur.reset(list[*seg.index]);
    } else {
      if (last) return void(cur[seg.key] = value);
      if (entry->kind == Schema::Kind::kLeaf) return d.add("--set " + here, "", "is a value: it has no keys inside");
      if (entry->kind == Schema::Kind::kList)
        return d.add("--set " + here, "", "is a list: give an index, e.g. " + here + "[0]");
      if (!cur[seg.key].IsDefined() || cur[seg.key].IsNull()) cur[seg.key] = YAML::Node(YAML::NodeType::Map);
      if (!cur[seg.key].IsMap()) return d.add("--set " + here, node_text(cur[seg.key]), "is not a map");
      cur.reset(cur[seg.key]);
    }
    schema = entry->sub.get();
  }
}

}  // namespace

void apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides, Diagnostics& diags) {
  for (const auto& text : overrides) apply_one(root, text, diags);
}

}  // namespace tentacle::yaml_detail
