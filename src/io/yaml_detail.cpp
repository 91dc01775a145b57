#include "yaml_detail.hpp"

#include <algorithm>
#include <cctype>

#include "tentacle/scenario/spec_fields.hpp"

namespace tentacle::yaml_detail {

std::string node_text(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "null";
  std::string text;
  if (node.IsScalar()) {
    text = node.Scalar();
  } else {
    YAML::Emitter out;
    out.SetMapFormat(YAML::Flow);
    out.SetSeqFormat(YAML::Flow);
    out << node;
    text = out.c_str();
  }
  // a message names the value, it does not repeat a huge one; cut at a UTF-8 character boundary
  constexpr std::size_t kMaxText = 120;
  if (text.size() <= kMaxText) return text;
  std::size_t cut = kMaxText;
  while (cut > 0 && (static_cast<unsigned char>(text[cut]) & 0xC0) == 0x80) --cut;
  return text.substr(0, cut) + "... (" + std::to_string(text.size()) + " characters)";
}

namespace {

// Levenshtein distance, case-insensitive (a key differing only in case is distance 0).
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      const std::size_t next = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = row[j];
      row[j] = next;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string unknown_key_rule(std::string_view key, const std::vector<std::string>& known) {
  // Close enough to suggest: one edit for keys of up to 3 characters, else max(2, length / 3);
  // a known key that starts with `key` counts as one edit.
  // (an empty key is close to nothing)
  const std::size_t limit = key.empty() ? 0 : key.size() <= 3 ? 1 : std::max<std::size_t>(2, key.size() / 3);
  const std::string* best = nullptr;
  std::size_t best_d = limit + 1;
  for (const auto& k : known) {
    std::size_t d = edit_distance(key, k);
    if (key.size() >= 3 && k.size() > key.size() && edit_distance(key, std::string_view(k).substr(0, key.size())) == 0)
      d = std::min<std::size_t>(d, 1);  // an abbreviation: `noise` for `noise_std`
    if (d < best_d) best_d = d, best = &k;
  }
  if (best != nullptr) return "unknown key (did you mean '" + *best + "'?)";
  std::string list;
  for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
  return "unknown key (known keys: " + list + ")";
}

const Schema::Entry* Schema::find(std::string_view key) const {
  for (const auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

std::vector<std::string> Schema::keys() const {
  std::vector<std::string> out;
  for (const auto& e : entries) out.push_back(e.key);
  return out;
}

namespace {

// Visitor of spec_fields.hpp that records the key tree.
class SchemaBuilder {
 public:
  explicit SchemaBuilder(Schema& s) : s_(s) {}
  template <class T>
  void value(std::string_view key, const T&) {
    s_.entries.push_back({std::string(key), Schema::Kind::kLeaf, nullptr});
  }
  template <class S>
  void section(std::string_view key, const S& sub) {
    s_.entries.push_back({std::string(key), Schema::Kind::kSection, build(sub)});
  }
  template <class S>
  void list(std::string_view key, const std::vector<S>&) {
    s_.entries.push_back({std::string(key), Schema::Kind::kList, build(S{})});
  }
  // a removed key stays a known leaf, so `--set` passes it to the reader, which names its replacement
  void retired(std::string_view key, std::string_view) { s_.entries.push_back({std::string(key), Schema::Kind::kLeaf, nullptr}); }
  template <class S>
  static std::shared_ptr<const Schema> build(const S& sub) {
    auto child = std::make_shared<Schema>();
    SchemaBuilder b(*child);
    describe(b, sub);
    return child;
  }

 private:
  Schema& s_;
};

}  // namespace

const Schema& scenario_schema() {
  static const std::shared_ptr<const Schema> schema = SchemaBuilder::build(ScenarioSpec{});
  return *schema;
}

YAML::Node merge_maps(const YAML::Node& base, const YAML::Node& over, const Schema& schema) {
  // Only the schema's keys are looked up (a fixed number of map lookups per level), and leaves are
  // shared, not cloned: linear in the input, and an alias is never expanded.
  YAML::Node out(YAML::NodeType::Map);
  const bool base_map = base.IsDefined() && base.IsMap(), over_map = over.IsDefined() && over.IsMap();
  for (const Schema::Entry& e : schema.entries) {
    const YAML::Node b = base_map ? base[e.key] : YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node o = over_map ? over[e.key] : YAML::Node(YAML::NodeType::Undefined);
    if (e.kind == Schema::Kind::kSection && e.sub && o.IsDefined() && o.IsMap())
      out[e.key] = merge_maps(b, o, *e.sub);
    else if (o.IsDefined())
      out[e.key] = o;
    else if (b.IsDefined())
      out[e.key] = b;
  }
  return out;
}

}  // namespace tentacle::yaml_detail
