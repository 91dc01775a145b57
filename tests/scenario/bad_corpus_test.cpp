// The corpus of malformed scenarios tests/data/bad/*.yaml: each file names, in `# expect:` comment
// lines, diagnostic lines that reading + validate() must produce (each exactly, as a whole line).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "scenario/test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle {
namespace {

std::vector<std::string> corpus() { return test::bad_corpus_files(); }

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> expectations(const std::string& text) { return test::expect_lines(text); }

class BadCorpus : public testing::TestWithParam<std::string> {};

TEST_P(BadCorpus, ReportsEveryExpectedLine) {
  const std::string path = test::source_path("tests/data/bad/" + GetParam());
  const std::string text = test::read_text(path);
  const auto expected = expectations(text);
  ASSERT_FALSE(expected.empty()) << GetParam() << " has no '# expect:' line";

  Diagnostics d;
  const ScenarioSpec spec = load_scenario_file(path, {}, d);
  d.append(validate(spec));
  ASSERT_FALSE(d.ok());
  const auto got = lines_of(d.to_string());
  for (const auto& e : expected)
    EXPECT_NE(std::find(got.begin(), got.end(), e), got.end()) << "missing: " << e << "\ngot:\n" << d.to_string();
  // nothing reported twice
  auto sorted = got;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end()) << d.to_string();
}

INSTANTIATE_TEST_SUITE_P(Files, BadCorpus, testing::ValuesIn(corpus()), [](const auto& info) {
  std::string n = info.param.substr(0, info.param.size() - 5);
  std::replace(n.begin(), n.end(), '-', '_');
  return n;
});

TEST(BadCorpusSize, AtLeast25Files) { EXPECT_GE(corpus().size(), 25u); }

TEST(BadCorpusSize, ManyProblemsFileReportsAllAtOnce) {
  const std::string path = test::source_path("tests/data/bad/many_problems.yaml");
  Diagnostics d;
  d.append(validate(load_scenario_file(path, {}, d)));
  EXPECT_EQ(d.items().size(), expectations(test::read_text(path)).size()) << d.to_string();
}

}  // namespace
}  // namespace tentacle
