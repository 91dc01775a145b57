#include "tentacle/view/run_reader.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/view/run_meta.hpp"
#include "tentacle/view/tvf1.hpp"

namespace tentacle::view {

namespace fs = std::filesystem;

namespace {

bool read_file(const fs::path& p, std::string& out) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  out = s.str();
  return static_cast<bool>(in) || in.eof();
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const std::size_t c = line.find(',', start);
    if (c == std::string_view::npos) {
      cells.push_back(line.substr(start));
      break;
    }
    cells.push_back(line.substr(start, c - start));
    start = c + 1;
  }
  return cells;
}

/// A CSV of numbers: header and rows (NaN for empty cells). False with `problem` on a malformed line.
struct Table {
  std::vector<std::string> header;
  std::vector<double> values;  // rows x header.size()
  std::size_t rows = 0;
};

bool parse_table(const std::string& text, Table& t, std::string& problem) {
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    if (line_no == 1) {
      for (auto c : split(line)) t.header.emplace_back(c);
      continue;
    }
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != t.header.size()) {
      problem = "line " + std::to_string(line_no) + ": " + std::to_string(cells.size()) + " cells, the header has " +
                std::to_string(t.header.size());
      return false;
    }
    for (auto c : cells) {
      double x = std::numeric_limits<double>::quiet_NaN();
      if (!c.empty()) {
        const auto r = std::from_chars(c.data(), c.data() + c.size(), x);
        if (r.ec != std::errc() || r.ptr != c.data() + c.size()) {
          problem = "line " + std::to_string(line_no) + ": '" + std::string(c) + "' is not a number";
          return false;
        }
      }
      t.values.push_back(x);
    }
    ++t.rows;
  }
  if (t.header.empty()) {
    problem = "empty file (no header)";
    return false;
  }
  return true;
}

int column(const Table& t, const std::string& name) {
  for (std::size_t i = 0; i < t.header.size(); ++i)
    if (t.header[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

std::optional<RunAssets> read_run_directory(const fs::path& dir, Diagnostics& diags) {
  const std::string field = "run_dir", value = dir.string();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    diags.add(field, value, fs::exists(dir, ec) ? "not a directory" : "no such directory");
    return std::nullopt;
  }
  std::string missing;
  for (const char* f : {"resolved.yaml", "summary.json", "shapes.csv"})
    if (!fs::is_regular_file(dir / f, ec)) missing += std::string(missing.empty() ? "" : ", ") + f;
  if (!missing.empty()) {
    diags.add(field, value, "not a run directory of tentacle run: missing " + missing);
    return std::nullopt;
  }
  const std::size_t before = diags.items().size();
  // resolved.yaml
  Diagnostics sd;
  const ScenarioSpec spec = load_scenario_file((dir / "resolved.yaml").string(), {}, sd);
  for (const auto& d : sd.items()) diags.add(field, value, "resolved.yaml: " + d.to_string());
  // summary.json
  RunFacts facts;
  {
    std::string text;
    nlohmann::json s;
    if (!read_file(dir / "summary.json", text)) {
      diags.add(field, value, "summary.json: cannot read");
    } else {
      s = nlohmann::json::parse(text, nullptr, false);
      if (s.is_discarded() || !s.is_object()) {
        diags.add(field, value, "summary.json: not a JSON object");
      } else {
        facts.status = s.value("status", std::string("unknown"));
        facts.message = s.value("message", std::string());
        if (s.contains("t_end") && s["t_end"].is_number()) facts.t_end = s["t_end"].get<double>();
      }
    }
  }
  // shapes.csv
  Table shapes;
  std::vector<double> snap_t;
  std::vector<float> positions, angles;
  long long points = 0;
  {
    std::string text, problem;
    if (!read_file(dir / "shapes.csv", text)) {
      diags.add(field, value, "shapes.csv: cannot read");
    } else if (!parse_table(text, shapes, problem)) {
      diags.add(field, value, "shapes.csv: " + problem);
    } else {
      const int ct = column(shapes, "t"), cth = column(shapes, "theta"), cq = column(shapes, "q"),
                cx = column(shapes, "x"), cy = column(shapes, "y"), cz = column(shapes, "z");
      if (ct < 0 || cth < 0 || cq < 0 || cx < 0 || cy < 0 || cz < 0) {
        diags.add(field, value, "shapes.csv: the header lacks one of t, theta, q, x, y, z");
      } else {
        const std::size_t w = shapes.header.size();
        std::vector<long long> counts;
        for (std::size_t r = 0; r < shapes.rows; ++r) {
          const double t = shapes.values[r * w + ct];
          if (snap_t.empty() || snap_t.back() != t) {
            snap_t.push_back(t);
            counts.push_back(0);
          }
          ++counts.back();
          const double* row = &shapes.values[r * w];
          positions.insert(positions.end(), {static_cast<float>(row[cx]), static_cast<float>(row[cy]),
                                             static_cast<float>(row[cz])});
          angles.insert(angles.end(), {static_cast<float>(row[cth]), static_cast<float>(row[cq])});
        }
        points = counts.empty() ? 0 : counts.front();
        for (std::size_t i = 0; i < counts.size(); ++i)
          if (counts[i] != points) {
            diags.add(field, value, "shapes.csv: snapshot t = " + format_number(snap_t[i]) + " has " +
                                        std::to_string(counts[i]) + " points, the first has " + std::to_string(points));
            break;
          }
      }
    }
  }
  // timeseries.csv (optional)
  Table series;
  std::vector<double> series_t;
  std::vector<float> series_v;
  if (fs::is_regular_file(dir / "timeseries.csv", ec)) {
    std::string text, problem;
    if (!read_file(dir / "timeseries.csv", text)) {
      diags.add(field, value, "timeseries.csv: cannot read");
    } else if (!parse_table(text, series, problem)) {
      diags.add(field, value, "timeseries.csv: " + problem);
    } else {
      const int ct = column(series, "t");
      if (ct < 0) {
        diags.add(field, value, "timeseries.csv: no t column");
      } else {
        const std::size_t w = series.header.size();
        series_t.reserve(series.rows);
        series_v.reserve(series.values.size());
        for (std::size_t r = 0; r < series.rows; ++r) series_t.push_back(series.values[r * w + ct]);
        for (double x : series.values) series_v.push_back(static_cast<float>(x));
      }
    }
  }
  if (diags.items().size() != before) return std::nullopt;

  facts.series = series.header;
  facts.frames = static_cast<long long>(snap_t.size());
  facts.points = points;
  RunAssets a;
  a.name = spec.name;
  a.dir = dir;
  a.dir_name = fs::absolute(dir).lexically_normal().filename().string();
  if (a.dir_name.empty()) a.dir_name = fs::absolute(dir).lexically_normal().parent_path().filename().string();
  a.meta_json = run_meta_json(spec, facts);
  const auto F = snap_t.size(), P = static_cast<std::size_t>(points), R = series_t.size(), C = series.header.size();
  a.frames = encode_tvf1({{"t", Dtype::kF64, {F}, snap_t.data()},
                          {"positions", Dtype::kF32, {F, P, 3}, positions.data()},
                          {"angles", Dtype::kF32, {F, P, 2}, angles.data()},
                          {"series_t", Dtype::kF64, {R}, series_t.data()},
                          {"series", Dtype::kF32, {R, C}, series_v.data()}},
                         nlohmann::json{{"type", "run"}, {"name", spec.name}}.dump());
  return a;
}

}  // namespace tentacle::view
