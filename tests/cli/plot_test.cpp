// `tentacle run --plot`: the run directory plus its figures (python/tentacle_plot.py, matplotlib).
#include <gtest/gtest.h>

#include "cli/cli_util.hpp"

namespace tentacle {
namespace {

using namespace test;

TEST(CliPlot, RunWithPlotWritesTheFigures) {
  TempDir tmp;
  const CliResult r = run_cli(tmp.path(), concat({"run", "--quiet", "--plot"}, short_run("0.5", "[0, 0.25, 0.5]")));
  // scripts/install-deps.sh installs python3-matplotlib: a missing module is a failure here, not a skip
  ASSERT_EQ(r.rc, 0) << r.out << r.err;
  const fs::path figures = tmp.path() / "tentacle-out" / "figures";
  for (const char* f : {"arm_snapshots.png", "error_evolution.png"}) {
    EXPECT_TRUE(fs::is_regular_file(figures / f)) << f;
    if (fs::is_regular_file(figures / f)) {
      EXPECT_EQ(read_text((figures / f).string()).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << f;
    }
  }
}

}  // namespace
}  // namespace tentacle
