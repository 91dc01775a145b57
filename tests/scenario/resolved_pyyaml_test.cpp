// resolved.yaml reads back the same in another YAML reader: PyYAML (YAML 1.1, python3-yaml) reads the
// to_yaml() text of every scenario in scenarios/ and compares each leaf with the C++ spec's value and
// type (pyyaml_readback.py). YAML 1.1 reads plain `off` as False and `4e-04` as a string.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <unistd.h>

#include "scenario/test_util.hpp"
#include "tentacle/scenario/enum_names.hpp"
#include "tentacle/scenario/spec_fields.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {
namespace {

// Visitor of spec_fields.hpp: one `path\ttype\tvalue` line per leaf (list elements one each).
class Expected {
 public:
  Expected(std::ostream& out, std::string prefix) : out_(out), prefix_(std::move(prefix)) {}
  void value(std::string_view key, double x) { real(path(key), x); }
  void value(std::string_view key, int x) { line(path(key), "int", std::to_string(x)); }
  void value(std::string_view key, unsigned long long x) { line(path(key), "int", std::to_string(x)); }
  void value(std::string_view key, bool x) { line(path(key), "bool", x ? "true" : "false"); }
  void value(std::string_view key, const std::string& x) { line(path(key), "str", x); }
  template <NamedEnum E>
  void value(std::string_view key, E x) {
    line(path(key), "str", std::string(enum_name(x)));
  }
  void value(std::string_view key, const Channels& x) { reals(key, x); }
  void value(std::string_view key, const std::vector<double>& x) { reals(key, x); }
  void value(std::string_view key, const std::vector<int>& x) {
    line(path(key), "list", std::to_string(x.size()));
    for (std::size_t i = 0; i < x.size(); ++i) line(indexed(key, i), "int", std::to_string(x[i]));
  }
  template <class S>
  void section(std::string_view key, const S& sub) {
    Expected child(out_, path(key));
    describe(child, sub);
  }
  template <class S>
  void list(std::string_view key, const std::vector<S>& items) {
    line(path(key), "list", std::to_string(items.size()));
    for (std::size_t i = 0; i < items.size(); ++i) {
      Expected child(out_, indexed(key, i));
      describe(child, items[i]);
    }
  }

 private:
  std::string path(std::string_view key) const { return prefix_.empty() ? std::string(key) : prefix_ + "." + std::string(key); }
  std::string indexed(std::string_view key, std::size_t i) const { return path(key) + "[" + std::to_string(i) + "]"; }
  void line(const std::string& p, const char* type, const std::string& v) { out_ << p << '\t' << type << '\t' << v << '\n'; }
  void real(const std::string& p, double x) {
    std::ostringstream s;
    s << std::setprecision(17) << x;
    line(p, "float", s.str());
  }
  template <class C>
  void reals(std::string_view key, const C& v) {
    line(path(key), "list", std::to_string(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i) real(indexed(key, i), v[i]);
  }
  std::ostream& out_;
  std::string prefix_;
};

std::vector<std::string> scenario_files() {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(test::source_path("scenarios")))
    // scenarios/sweeps/ holds sweep files, not scenarios (tests/sweep/sweep_plan_test.cpp checks them)
    if (e.path().parent_path().filename() != "sweeps" && e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ResolvedYaml, EveryScenarioReadsBackTheSameInPyYAML) {
  ASSERT_TRUE(std::filesystem::exists("/usr/bin/python3")) << "no /usr/bin/python3: bash scripts/install-deps.sh installs it";
  const auto files = scenario_files();
  ASSERT_GE(files.size(), 8u);
  const auto dir = std::filesystem::temp_directory_path() / ("tentacle_pyyaml_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const auto& f : files) {
    Diagnostics d;
    const ScenarioSpec spec = load_scenario_file(f, {}, d);
    ASSERT_TRUE(d.ok()) << f << "\n" << d.to_string();
    const auto yaml_path = dir / "resolved.yaml", tsv_path = dir / "expected.tsv";
    std::ofstream(yaml_path) << to_yaml(spec);
    {
      std::ofstream tsv(tsv_path);
      Expected e(tsv, "");
      describe(e, spec);
    }
    const std::string cmd = "/usr/bin/python3 " + test::source_path("tests/scenario/pyyaml_readback.py") + " " +
                            yaml_path.string() + " " + tsv_path.string() + " > " + (dir / "out.txt").string() + " 2>&1";
    const int rc = std::system(cmd.c_str());
    EXPECT_EQ(rc, 0) << f << ":\n" << test::read_text((dir / "out.txt").string());
  }
  std::filesystem::remove_all(dir);
}

// The spellings themselves: a YAML 1.1 bool word as an enum name is quoted, reals carry '.' and a signed exponent.
TEST(ResolvedYaml, QuotesYaml11BoolWordsAndWritesRealsWithADot) {
  ScenarioSpec s = test::base_spec();
  s.plant.gravity = GravityModel::kOff;
  s.plant.area = 4e-4;
  s.plant.length = 2.0;
  s.integrator.dt = 1e-5;
  const std::string y = to_yaml(s);
  EXPECT_NE(y.find("gravity: \"off\""), std::string::npos) << y;
  EXPECT_NE(y.find("area: 4.0e-04"), std::string::npos) << y;
  EXPECT_NE(y.find("length: 2.0\n"), std::string::npos) << y;
  EXPECT_NE(y.find("dt: 1.0e-05"), std::string::npos) << y;
  Diagnostics d;
  EXPECT_EQ(parse_scenario(y, {}, d), s);
  EXPECT_TRUE(d.ok()) << d.to_string();
}

}  // namespace
}  // namespace tentacle
