// CheckedFile (io/checked_file.hpp) on /dev/full, the kernel's always-full device (ENOSPC on every write),
// and OutputDirectory (io/output_directory.hpp) without the CLI: staging, discard, publish, lock, refusal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>

#include "tentacle/io/checked_file.hpp"
#include "tentacle/io/output_directory.hpp"

namespace tentacle {
namespace {

namespace fs = std::filesystem;

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const OutputError& e) {
    return e.what();
  }
  return "(no OutputError)";
}

TEST(CheckedFile, FullDeviceFailsAtCloseNamingTheFileAndTheReason) {
  ASSERT_TRUE(fs::exists("/dev/full")) << "Linux's /dev/full (every write fails with ENOSPC) is missing";
  // a small write sits in the buffer: the failure comes at close (fflush), never silently
  CheckedFile f("/dev/full", "o/summary.json");
  f.write(std::string(100, 'x'));
  EXPECT_EQ(message_of([&] { f.close(); }), "cannot write o/summary.json: No space left on device");
  EXPECT_FALSE(f.is_open());
}

TEST(CheckedFile, FullDeviceFailsAtTheWriteThatOverflowsTheBuffer) {
  ASSERT_TRUE(fs::exists("/dev/full")) << "Linux's /dev/full (every write fails with ENOSPC) is missing";
  CheckedFile f("/dev/full", "o/timeseries.csv");
  EXPECT_EQ(message_of([&] { f.write(std::string(1 << 17, 'x')); }), "cannot write o/timeseries.csv: No space left on device");
}

TEST(CheckedFile, MissingDirectoryFailsAtCreation) {
  EXPECT_EQ(message_of([] { CheckedFile f("/nonexistent-dir/x.csv"); }),
            "cannot create /nonexistent-dir/x.csv: No such file or directory");
}

class TmpDir {
 public:
  TmpDir() {
    std::string t = (fs::temp_directory_path() / "tentacle-outdir-XXXXXX").string();
    if (mkdtemp(t.data()) == nullptr) throw std::runtime_error("mkdtemp");
    path = t;
  }
  ~TmpDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

std::size_t count_entries(const fs::path& d) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

TEST(OutputDirectory, UnpublishedRunLeavesNothing) {
  TmpDir tmp;
  {
    OutputDirectory out(tmp.path / "o", false);
    EXPECT_EQ(out.staging().parent_path(), tmp.path);
    CheckedFile f = out.open("summary.json");
    EXPECT_EQ(f.display(), (tmp.path / "o" / "summary.json").string());
    f.write(std::string("{}\n"));
    f.close();
    EXPECT_FALSE(fs::exists(tmp.path / "o")) << "not visible before publish";
  }
  EXPECT_EQ(count_entries(tmp.path), 0u) << "staging directory and lock removed";
}

TEST(OutputDirectory, PublishRenamesAndALockedDirectoryIsRefused) {
  TmpDir tmp;
  {
    OutputDirectory out(tmp.path / "o", false);
    // the same directory by another spelling is the same lock
    const std::string busy = message_of([&] { OutputDirectory again(tmp.path / "." / "o/", true); });
    EXPECT_NE(busy.find("another tentacle run is writing this output directory (pid " + std::to_string(getpid())),
              std::string::npos)
        << busy;
    CheckedFile f = out.open("summary.json");
    f.write(std::string("{\"status\": \"ok\"}\n"));
    f.close();
    out.publish();
    EXPECT_TRUE(out.published());
  }
  EXPECT_EQ(count_entries(tmp.path), 1u);
  std::ifstream in(tmp.path / "o" / "summary.json");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "{\"status\": \"ok\"}");
  // now an earlier run: refused without force, with its status in the message
  const std::string refused = message_of([&] { OutputDirectory o(tmp.path / "o", false); });
  EXPECT_NE(refused.find("holds the files of an earlier run (summary.json: status \"ok\"); use --force"),
            std::string::npos)
      << refused;
  EXPECT_EQ(count_entries(tmp.path), 1u) << "a refusal leaves no lock or staging behind";
}

}  // namespace
}  // namespace tentacle
