// Determinism (io/run_writer.hpp): the same scenario and seed give byte-identical files, except
// summary.json's wall_seconds; another seed with sensor noise gives another run.
#include <gtest/gtest.h>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

// The default with noisy angle readings (sensing/sampler.hpp) fed to the law sampled at 10 kHz, 0.5 s.
std::vector<std::string> noisy() {
  return concat({"--set", "sensors.angle_network.sampling.noise_std=1e-3", "--set", "controller.timing=sampled",
                 "--set", "controller.rate_hz=10000", "--set", "integrator.dt=1e-4"},
                short_run("0.5", "[0, 0.25, 0.5]"));
}

void expect_identical_runs(const fs::path& a, const fs::path& b) {
  for (const char* f : {"timeseries.csv", "shapes.csv", "resolved.yaml"})
    EXPECT_TRUE(read_text((a / f).string()) == read_text((b / f).string())) << f << " differs";
  nlohmann::json ja = read_json((a / "summary.json").string()), jb = read_json((b / "summary.json").string());
  ASSERT_TRUE(ja.contains("wall_seconds"));
  ja.erase("wall_seconds");
  jb.erase("wall_seconds");
  EXPECT_EQ(ja, jb);
}

TEST(CliDeterminism, DefaultTwiceGivesIdenticalFiles) {
  TempDir tmp;
  ASSERT_EQ(run_cli(tmp.path(), {"run", "--quiet", "--out", "a"}).rc, 0);
  ASSERT_EQ(run_cli(tmp.path(), {"run", "--quiet", "--out", "b"}).rc, 0);
  expect_identical_runs(tmp.path() / "a", tmp.path() / "b");
}

TEST(CliDeterminism, NoisyRunTwiceGivesIdenticalFilesAndAnotherSeedDiffers) {
  TempDir tmp;
  for (const char* out : {"a", "b"}) {
    const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet", "--out", out}, noisy()));
    ASSERT_EQ(r.rc, 0) << r.err;
  }
  expect_identical_runs(tmp.path() / "a", tmp.path() / "b");
  EXPECT_EQ(read_json(tmp / "a/summary.json").at("status"), "ok");

  const CliResult r2 = run_cli(tmp.path(), concat({"run", "--quiet", "--out", "seed2", "--set", "seed=2"}, noisy()));
  ASSERT_EQ(r2.rc, 0) << r2.err;
  EXPECT_EQ(parse_ok(read_text(tmp / "seed2/resolved.yaml")).seed, 2u);
  EXPECT_FALSE(read_text(tmp / "a/timeseries.csv") == read_text(tmp / "seed2/timeseries.csv"))
      << "seed 2 gave the same noisy run as seed 1";
}

}  // namespace
}  // namespace tentacle
