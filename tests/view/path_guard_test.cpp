// The server's only way to a file: resolve_web_path refuses traversal in every spelling, control characters,
// symlinks out of the web directory and directories.
#include <gtest/gtest.h>

#include "tentacle/view/path_guard.hpp"
#include "view/view_test_util.hpp"

namespace tentacle::test {
namespace {

class PathGuard : public testing::Test {
 protected:
  void SetUp() override {
    root = fs::canonical(stub_web_dir(tmp.path()));
    fs::create_directories(root / "sub");
    write_text(root / "sub" / "a.js", "a");
    write_text(tmp.path() / "secret.txt", "secret");
    fs::create_symlink(tmp.path() / "secret.txt", root / "leak.txt");
    fs::create_symlink(root / "viewer.js", root / "inside.js");
  }
  TempDir tmp;
  fs::path root;
};

TEST_F(PathGuard, ServesRegularFilesInside) {
  EXPECT_EQ(view::resolve_web_path(root, "/"), root / "index.html");
  EXPECT_EQ(view::resolve_web_path(root, "/index.html"), root / "index.html");
  EXPECT_EQ(view::resolve_web_path(root, "/viewer.js"), root / "viewer.js");
  EXPECT_EQ(view::resolve_web_path(root, "/sub/a.js"), root / "sub" / "a.js");
  EXPECT_EQ(view::resolve_web_path(root, "/sub%2Da.js"), std::nullopt);  // decodes to "sub-a.js": absent
  EXPECT_EQ(view::resolve_web_path(root, "/inside.js"), root / "viewer.js");  // a symlink that stays inside
}

TEST_F(PathGuard, RefusesTraversalControlCharactersAndOutsideLinks) {
  for (const char* p :
       {"/../secret.txt", "/sub/../../secret.txt", "/%2e%2e/secret.txt", "/%2E%2E/secret.txt", "/.%2e/secret.txt",
        "/..%2fsecret.txt", "/sub%2fa.js", "/sub%2Fa.js", "/%5c..%5csecret.txt", "/..\\secret.txt", "/index.html%00",
        "/./index.html", "//index.html", "/sub/", "/sub", "/leak.txt", "index.html", "http://127.0.0.1/index.html",
        "/etc/passwd", "/%", "/%4", "/%zz", "/a\tb", "/missing.js"})
    EXPECT_EQ(view::resolve_web_path(root, p), std::nullopt) << p;
  const std::string abs = "/" + (tmp.path() / "secret.txt").string();  // "//tmp/...": an empty segment
  EXPECT_EQ(view::resolve_web_path(root, abs), std::nullopt);
}

}  // namespace
}  // namespace tentacle::test
