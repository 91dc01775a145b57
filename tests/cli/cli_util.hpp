#pragma once
// Helpers of the end-to-end CLI tests: a fresh temporary directory per test, running the `tentacle`
// executable (TENTACLE_CLI) as a subprocess with stdout/stderr captured to files, and reading the
// files of a run directory (CSV tables, summary.json, scenario YAML).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "scenario/test_util.hpp"
#include "tentacle/io/scenario_yaml.hpp"

namespace tentacle::test {

namespace fs = std::filesystem;

/// A fresh directory under temp_directory_path(), removed at the end of a passing test (kept, and its
/// path printed, when the test failed).
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "tentacle-cli-XXXXXX").string();
    if (mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed for " + tmpl);
    path_ = tmpl;
  }
  ~TempDir() {
    if (testing::Test::HasFailure()) {
      std::cerr << "(test files kept in " << path_.string() << ")\n";
      return;
    }
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }
  [[nodiscard]] std::string operator/(const std::string& rel) const { return (path_ / rel).string(); }

 private:
  fs::path path_;
};

struct CliResult {
  int rc = -1;      ///< exit code (-1: did not exit normally)
  std::string out;  ///< captured stdout
  std::string err;  ///< captured stderr
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// Runs `tentacle ARGS...` in the directory `cwd`; stdout and stderr go to files in `cwd`. `env`: "NAME=value ..."
/// put before the command ("" none).
inline CliResult run_cli(const fs::path& cwd, const std::vector<std::string>& args, const std::string& env = "") {
  const fs::path out = cwd / ".cli-stdout", err = cwd / ".cli-stderr";
  // appended piece by piece (GCC 12's -Wstringop-overflow misfires on `"literal" + std::string&&` chains here)
  std::string cmd = "cd ";
  cmd += shell_quote(cwd.string());
  cmd += " && ";
  if (!env.empty()) cmd += env, cmd += ' ';
  cmd += shell_quote(TENTACLE_CLI);
  for (const auto& a : args) cmd += ' ', cmd += shell_quote(a);
  cmd += " >", cmd += shell_quote(out.string());
  cmd += " 2>", cmd += shell_quote(err.string());
  cmd += " </dev/null";
  const int status = std::system(cmd.c_str());
  CliResult r;
  r.rc = (status != -1 && WIFEXITED(status)) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out.string());
  r.err = read_text(err.string());
  fs::remove(out);
  fs::remove(err);
  return r;
}

/// The --set arguments that shorten the default (Sequence 1, 4 s) to `duration` seconds; its snapshot
/// list must be shortened with it (validate(): snapshots lie within the total duration).
inline std::vector<std::string> short_run(const std::string& duration, const std::string& snapshots) {
  return {"--set", "phases[0].duration=" + duration, "--set", "output.snapshots=" + snapshots};
}

inline std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

/// A CSV file: header names and rows of cells (empty cells kept as "").
struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] int column(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

inline Csv read_csv(const std::string& path) {
  Csv csv;
  std::istringstream in(read_text(path));
  std::string line;
  if (std::getline(in, line)) csv.header = split_csv_line(line);
  while (std::getline(in, line)) csv.rows.push_back(split_csv_line(line));
  return csv;
}

/// Parses a whole cell as a double; false for text that is not exactly one number.
inline bool parse_number(const std::string& cell, double& x) {
  if (cell.empty()) return false;
  char* end = nullptr;
  x = std::strtod(cell.c_str(), &end);
  return end == cell.c_str() + cell.size();
}

/// The value of a cell that must hold a finite number (a test failure otherwise).
inline double number(const std::string& cell) {
  double x = 0.0;
  EXPECT_TRUE(parse_number(cell, x) && std::isfinite(x)) << "not a finite number: '" << cell << "'";
  return x;
}

/// shapes.csv rows grouped by their t (in file order of first appearance).
inline std::vector<std::pair<double, int>> snapshot_row_counts(const Csv& shapes) {
  std::vector<std::pair<double, int>> out;
  for (const auto& row : shapes.rows) {
    const double t = number(row.at(0));
    if (out.empty() || out.back().first != t) out.emplace_back(t, 0);
    ++out.back().second;
  }
  return out;
}

inline nlohmann::json read_json(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

/// parse_scenario on YAML text, expecting no problem.
inline ScenarioSpec parse_ok(const std::string& yaml) {
  Diagnostics d;
  ScenarioSpec s = parse_scenario(yaml, {}, d);
  EXPECT_TRUE(d.ok()) << d.to_string();
  return s;
}

}  // namespace tentacle::test
