// The run-directory reader on a real run made by the CLI: the meta, and frames whose positions equal shapes.csv as
// float and whose series equal timeseries.csv; a directory that is not a run directory gets a message naming what
// is missing.
#include <gtest/gtest.h>

#include <cmath>

#include "tentacle/view/run_reader.hpp"
#include "view/view_test_util.hpp"

namespace tentacle::test {
namespace {

TEST(RunReader, FramesEqualTheRunsFiles) {
  TempDir tmp;
  const fs::path dir = make_tiny_run(tmp.path(), "run");
  Diagnostics d;
  const auto a = view::read_run_directory(dir, d);
  ASSERT_TRUE(a.has_value()) << d.to_string();
  EXPECT_EQ(a->dir_name, "run");
  EXPECT_EQ(a->name, "seq1");

  const Csv shapes = read_csv((dir / "shapes.csv").string());
  const Csv series = read_csv((dir / "timeseries.csv").string());
  const auto counts = snapshot_row_counts(shapes);
  ASSERT_EQ(counts.size(), 3u);
  const std::size_t F = counts.size(), P = static_cast<std::size_t>(counts[0].second);

  const auto meta = nlohmann::json::parse(a->meta_json);
  EXPECT_EQ(meta["plant"], "distributed");
  EXPECT_EQ(meta["dimension"], 2);
  EXPECT_EQ(meta["length"], 1.0);
  EXPECT_EQ(meta["status"], "ok");  // summary.json status of a run that ran to the end
  EXPECT_EQ(meta["frames"]["count"], F);
  EXPECT_EQ(meta["frames"]["points"], P);
  EXPECT_EQ(meta["series"].size(), series.header.size());
  for (std::size_t c = 0; c < series.header.size(); ++c) EXPECT_EQ(meta["series"][c], series.header[c]);
  ASSERT_EQ(meta["phases"].size(), 1u);
  EXPECT_EQ(meta["phases"][0]["t_end"], 0.2);
  EXPECT_EQ(meta["segments"], nlohmann::json::array({0.5, 1.0}));

  const Tvf v = decode_tvf(a->frames);
  const auto t = v.values<double>("t");
  const auto pos = v.values<float>("positions");
  const auto ang = v.values<float>("angles");
  ASSERT_EQ(t.size(), F);
  ASSERT_EQ(pos.size(), F * P * 3);
  ASSERT_EQ(ang.size(), F * P * 2);
  const int cx = shapes.column("x"), cth = shapes.column("theta"), cq = shapes.column("q");
  for (std::size_t r = 0; r < shapes.rows.size(); ++r) {
    const auto& row = shapes.rows[r];
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(pos[3 * r + k], static_cast<float>(number(row[cx + k]))) << "shapes.csv row " << r;
    ASSERT_EQ(ang[2 * r], static_cast<float>(number(row[cth])));
    ASSERT_EQ(ang[2 * r + 1], static_cast<float>(number(row[cq])));
  }
  for (std::size_t f = 0; f < F; ++f) EXPECT_EQ(t[f], counts[f].first);

  const auto st = v.values<double>("series_t");
  const auto sv = v.values<float>("series");
  const std::size_t R = series.rows.size(), C = series.header.size();
  ASSERT_EQ(st.size(), R);
  ASSERT_EQ(sv.size(), R * C);
  for (std::size_t r = 0; r < R; ++r) {
    EXPECT_EQ(st[r], number(series.rows[r][0]));
    for (std::size_t c = 0; c < C; ++c) {
      double x = 0.0;
      if (parse_number(series.rows[r][c], x)) ASSERT_EQ(sv[r * C + c], static_cast<float>(x)) << r << "," << c;
      else ASSERT_TRUE(std::isnan(sv[r * C + c])) << r << "," << c;
    }
  }
}

TEST(RunReader, NotARunDirectoryNamesWhatIsMissing) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "empty");
  write_text(tmp.path() / "empty" / "summary.json", "{}");
  Diagnostics d;
  EXPECT_FALSE(view::read_run_directory(tmp.path() / "empty", d).has_value());
  EXPECT_EQ(d.to_string(), "run_dir = " + (tmp.path() / "empty").string() +
                               ": not a run directory of tentacle run: missing resolved.yaml, shapes.csv\n");
  Diagnostics d2;
  EXPECT_FALSE(view::read_run_directory(tmp.path() / "nope", d2).has_value());
  EXPECT_EQ(d2.to_string(), "run_dir = " + (tmp.path() / "nope").string() + ": no such directory\n");
}

TEST(RunReader, MalformedFilesAreReportedAllAtOnce) {
  TempDir tmp;
  const fs::path dir = make_tiny_run(tmp.path(), "run");
  write_text(dir / "summary.json", "{not json");
  write_text(dir / "shapes.csv", "t,s,theta,q,x,y,z,kappa_theta,kappa_q\n0,0,1,2,3,4,5,6\n");
  Diagnostics d;
  EXPECT_FALSE(view::read_run_directory(dir, d).has_value());
  const std::string text = d.to_string();
  EXPECT_NE(text.find("summary.json: not a JSON object"), std::string::npos) << text;
  EXPECT_NE(text.find("shapes.csv: line 2: 8 cells, the header has 9"), std::string::npos) << text;
}

}  // namespace
}  // namespace tentacle::test
