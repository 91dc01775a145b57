// Hostile input (issue 8): nothing hangs or grows without bound, validate() says everything a run would
// refuse, and the messages name the field and stay readable.
#include <gtest/gtest.h>

#include <ctime>
#include <functional>
#include <string>

#include "scenario/test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {
namespace {

// Reading + validate(), as the CLI does; the diagnostic lines.
std::string problems(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  Diagnostics d;
  const ScenarioSpec s = parse_scenario(yaml, sets, d);
  d.append(validate(s));
  return d.to_string();
}

bool has(const std::string& text, const std::string& line) { return text.find(line + "\n") != std::string::npos; }

// CPU seconds of f (not wall time: the machine may be shared)
double seconds_of(const std::function<void()>& f) {
  const std::clock_t t0 = std::clock();
  f();
  return static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
}

// yaml-cpp 0.7's LoadAll loops forever on these, allocating (upstream issue 1040).
TEST(InputHardening, LoneCommaAndFriendsAreSyntaxErrorsNotHangs) {
  EXPECT_EQ(problems(","), "yaml: syntax error at line 1, column 1: unexpected token (it starts no value)\n");
  EXPECT_EQ(problems("name: a\n---\n,\n"),
            "yaml: syntax error at line 3, column 1: unexpected token (it starts no value)\n");
  EXPECT_EQ(problems("  ,\n"), "yaml: syntax error at line 1, column 3: unexpected token (it starts no value)\n");
  EXPECT_TRUE(has(problems("a: 1\n---\nb: 2\n---\nc: 3\n"),
                  "yaml: a scenario file holds one document, found 3 (only the first is read)"));
}

// A sub-kilobyte file of nested map aliases (10^9 leaves once expanded), merged into a phase's controller
// key by key: was minutes and gigabytes (the merge recursed into every aliased map).
TEST(InputHardening, AliasBombInTheMergedControllerIsLinear) {
  const std::string keys = "abcdefghij";
  auto level = [&](const std::string& value) {
    std::string m = "{";
    for (char k : keys) m += std::string(m.size() > 1 ? ", " : "") + k + ": " + value;
    return m + "}";
  };
  std::string y = "controller:\n  m0: &m0 " + level("1") + "\n";
  for (int i = 1; i <= 9; ++i)
    y += "  m" + std::to_string(i) + ": &m" + std::to_string(i) + " " + level("*m" + std::to_string(i - 1)) + "\n";
  y += "  target: *m9\nphases:\n  - {name: p1, controller: {target: *m9, m9: *m9}}\n";
  ASSERT_LT(y.size(), 1024u);
  std::string out;
  const double t = seconds_of([&] { out = problems(y); });
  EXPECT_LT(t, 5.0) << out;
  EXPECT_NE(out.find("controller.m9: unknown key"), std::string::npos) << out;
  EXPECT_NE(out.find("controller.target.a: unknown key"), std::string::npos) << out;
  EXPECT_LT(out.size(), 8000u) << out;  // values cut, never expanded
}

// A 1.5 MB controller of unknown keys, over several phases: was 12 s and 800 MB in the merge.
TEST(InputHardening, HugeControllerMapMergesOnlyTheSchemaKeys) {
  // n unknown controller keys and 20 phases that each merge the scenario controller: the merge must be linear
  // in the input (it was 12 s and 800 MB at 1.5 MB). Timed at n and 2n: the CPU time doubles (ratio 2) when
  // linear and quadruples when quadratic; the ratio, unlike a wall-clock bound, holds under the sanitizers too.
  auto file = [](int n) {
    std::string y = "controller:\n";
    for (int i = 0; i < n; ++i) y += "  unknown_key_" + std::to_string(i) + ": 1\n";
    y += "phases:\n";
    for (int i = 0; i < 20; ++i) y += "  - {name: p" + std::to_string(i) + ", controller: {k1: 3}}\n";
    return y;
  };
  const std::string half = file(31000), full = file(62000);
  ASSERT_GT(full.size(), 1'400'000u);
  Diagnostics dh, d;
  ScenarioSpec s;
  const double th = seconds_of([&] { s = parse_scenario(half, {}, dh); });
  const double t = seconds_of([&] { s = parse_scenario(full, {}, d); });
  EXPECT_LT(t / th, 3.0) << "t(31000 keys) = " << th << " s, t(62000 keys) = " << t << " s";
  EXPECT_EQ(dh.items().size(), 31000u);
  EXPECT_EQ(d.items().size(), 62000u);  // each unknown key once, under controller.
  ASSERT_EQ(s.phases.size(), 20u);
  EXPECT_EQ(s.phases[19].controller.k1, (Channels{3, 3}));
}

TEST(InputHardening, AQuotedNumberIsAString) {
  const std::string out = problems("plant: {length: \"1.5\", nodes: '96'}\nseed: \"3\"\nsensors: {tip_curvature: {enabled: \"true\"}}\n");
  EXPECT_TRUE(has(out, "plant.length = \"1.5\": must be a number (a quoted value is a string)")) << out;
  EXPECT_TRUE(has(out, "plant.nodes = \"96\": must be an integer (a quoted value is a string)")) << out;
  EXPECT_TRUE(has(out, "seed = \"3\": must be an unsigned integer (a quoted value is a string)")) << out;
  EXPECT_TRUE(has(out, "sensors.tip_curvature.enabled = \"true\": must be true or false (a quoted value is a string)"))
      << out;
  EXPECT_EQ(problems("plant: {gravity: \"off\", base: 'clamped'}\n"), "");  // a quoted enum name is its name
}

TEST(InputHardening, EveryStringIsUtf8) {
  EXPECT_EQ(problems("name: \"ab\xff\"\n"), "name = ab\\xFF: must be valid UTF-8 text\n");
  EXPECT_EQ(problems("phases:\n  - {name: \"\xc0\xaf\"}\n"), "phases[0].name = \\xC0\\xAF: must be valid UTF-8 text\n");
  EXPECT_EQ(problems("name: \"\xce\xbb-arm \xe2\x9c\x93\"\n"), "");  // λ and ✓ are fine
}

TEST(InputHardening, ListsReportEveryBadElement) {
  const std::string out = problems("sensors: {angle_network: {positions: [a, 0.5, b, \"1\"]}}\nplant: {segments: [x, y]}\n");
  EXPECT_TRUE(has(out, "sensors.angle_network.positions[0] = a: must be a number")) << out;
  EXPECT_TRUE(has(out, "sensors.angle_network.positions[2] = b: must be a number")) << out;
  EXPECT_TRUE(has(out, "sensors.angle_network.positions[3] = \"1\": must be a number (a quoted value is a string)")) << out;
  EXPECT_TRUE(has(out, "plant.segments[0] = x: must be a number")) << out;
  EXPECT_TRUE(has(out, "plant.segments[1] = y: must be a number")) << out;
}

TEST(InputHardening, AnOverlongSetIndexIsOutOfRangeNotAWrap) {
  // 2^64 + 0 would wrap to phases[0]
  EXPECT_EQ(problems("", {"phases[18446744073709551616].duration=1"}),
            "--set phases[18446744073709551616]: index out of range (the scenario has 1 entry)\n");
  EXPECT_EQ(problems("", {"phases[99999999999999999999999999].duration=1"}),
            "--set phases[99999999999999999999999999]: index out of range (the scenario has 1 entry)\n");
}

TEST(InputHardening, AScalarDocumentGetsOneMessage) {
  EXPECT_EQ(problems("42\n"), "yaml: the document must be a map of sections (plant, controller, phases, ...)\n");
  EXPECT_EQ(problems("[1, 2]\n"), "yaml: the document must be a map of sections (plant, controller, phases, ...)\n");
}

TEST(InputHardening, TheOldCylinderKeyNamesTheNewOne) {
  // the one mechanism for removed keys (spec_fields.hpp retired()), in files and through --set
  const std::string moved = "was removed: use world.cylinder.radius";
  EXPECT_EQ(problems("output: {cylinder_radius: 0.1}\n"), "output.cylinder_radius = 0.1: " + moved + "\n");
  EXPECT_EQ(problems("", {"output.cylinder_radius=0.1"}), "output.cylinder_radius = 0.1: " + moved + "\n");
  Diagnostics d;
  const ScenarioSpec s = parse_scenario("world: {cylinder: {radius: 0.1}}\n", {}, d);
  EXPECT_TRUE(d.ok()) << d.to_string();
  EXPECT_EQ(s.world.cylinder.radius, 0.1);
  EXPECT_TRUE(has(problems("world: {cylinder: {radius: -1}}\n"), "world.cylinder.radius = -1: must be >= 0"));
}

// Every run is bounded before it starts (docs/input_limits.md).
TEST(InputHardening, RunsAreBoundedBeforeTheyStart) {
  EXPECT_EQ(problems("", {"phases[0].duration=1e12"}),
            "phases[0].duration = 1e+12: takes 1e+15 steps of integrator.dt = 0.001, above "
            "limits.max_steps = 100000000\n");
  // one message per value: beyond the magnitude bounds, the step count is not computed
  EXPECT_EQ(problems("", {"phases[0].duration=1e300"}),
            "phases[0].duration = 1e+300: must be 0 or of magnitude in [1e-30, 1e+30] (beyond, the model's products of "
            "such numbers overflow or underflow)\n");
  const std::string tiny_dt = problems("", {"integrator.dt=1e-29"});
  EXPECT_NE(tiny_dt.find("phases[0].duration = 4: takes 4.0000000000000004e+29 steps"), std::string::npos) << tiny_dt;
  EXPECT_EQ(problems("", {"phases[0].duration=1000", "output.sample_every=0"}), "");  // 1000002 rows: fine
  EXPECT_TRUE(has(problems("", {"phases[0].duration=10000", "output.sample_every=0"}),
                  "output.sample_every = 0: records 10000002 rows of timeseries.csv, above limits.max_rows = 2000000 "
                  "(raise output.sample_every or the limit)"));
  EXPECT_EQ(problems("", {"phases[0].duration=10000", "output.sample_every=0", "limits.max_rows=20000000"}), "");
  EXPECT_EQ(problems("", {"output.sample_every=1e20"}),
            "output.sample_every = 1e+20: is 1e+23 steps of integrator.dt = 0.001, above limits.max_steps = 100000000\n");
  EXPECT_EQ(problems("", {"output.snapshot_every=0.001", "phases[0].duration=100"}),
            "output.snapshot_every = 0.001: records 9700097 rows of shapes.csv, above limits.max_snapshot_rows = 2000000\n");
  EXPECT_TRUE(has(problems("", {"plant.nodes=200000"}),
                  "plant.nodes = 200000: must be in [8, 100000] (the upper bound is limits.max_nodes)"));
  EXPECT_TRUE(has(problems("plant: {kind: chain}\n", {"plant.vertebrae=10000000"}),
                  "plant.vertebrae = 10000000: must be <= limits.max_links = 10000 (the chain's rigid links)"));
  EXPECT_TRUE(has(problems("", {"limits.max_steps=0"}), "limits.max_steps = 0: must be in [1, 2^53 = 9007199254740992]"));
}

// validate() says what compile() would refuse, and physics inputs that would silently lose their meaning.
TEST(InputHardening, NumbersThatOverflowTheModelAreRefused) {
  const std::string m = "must be 0 or of magnitude in [1e-30, 1e+30] (beyond, the model's products of such numbers "
                        "overflow or underflow)";
  EXPECT_TRUE(has(problems("", {"sensors.angle_network.width=1e-300"}), "sensors.angle_network.width = 1e-300: " + m));
  EXPECT_TRUE(has(problems("", {"sensors.angle_network.width=1e300"}), "sensors.angle_network.width = 1e+300: " + m));
  EXPECT_TRUE(has(problems("", {"plant.length=1e308", "plant.segments=[1e308]"}), "plant.length = 1e+308: " + m));
  EXPECT_TRUE(has(problems("plant: {kind: chain}\n", {"plant.chain.gravity_direction=[1e200, 0, 0]"}),
                  "plant.chain.gravity_direction[0] = 1e+200: " + m));
  // inside the range, a width the grid does not resolve: was design_failed at t = 0 after validating
  EXPECT_EQ(problems("", {"sensors.angle_network.width=1e-12", "sensors.angle_network.positions=[1.0]"}),
            "sensors.angle_network.width = 1e-12: must be >= one grid interval plant.length / plant.nodes = "
            "0.010416666666666666 (a narrower weight is not resolved by the grid)\n");
}

TEST(InputHardening, ADisabledNetworkHasNoPositionRules) {
  EXPECT_EQ(problems("sensors: {angle_network: {enabled: false, positions: [2, 1, 5], width: 0}}\n"), "");
  EXPECT_TRUE(has(problems("sensors: {angle_network: {positions: [2, 1]}}\n"),
                  "sensors.angle_network.positions[0] = 2: must be in [0, 1] (plant.length)"));
}

TEST(InputHardening, LongValuesAreCutInMessages) {
  std::string y = "plant: {length: [";
  for (int i = 0; i < 1000; ++i) y += (i ? ", " : "") + std::to_string(i);
  y += "]}\n";
  const std::string out = problems(y);
  EXPECT_LT(out.size(), 300u) << out;
  EXPECT_NE(out.find("... ("), std::string::npos) << out;
}

}  // namespace
}  // namespace tentacle
