#pragma once
/// \file path_guard.hpp
/// Which file of the web directory a request path names, if any (the server's only way to a file, docs/viewer.md
/// "Safety"). Refused (nullopt): a path not starting with '/', a `..` or `.` segment, an empty segment (`//`), a
/// backslash, NUL or any control character, a percent-encoded '.', '/', '\\' or NUL (`%2e`, `%2f`, `%5c`, `%00`, any
/// case), a malformed escape; then the path (other escapes decoded) resolved with realpath must be a regular file
/// inside realpath(web_dir), so a symlink in the web dir pointing outside is refused too. "/" names index.html.

#include <filesystem>
#include <optional>
#include <string_view>

namespace tentacle::view {

/// The real path of the regular file under `web_root` (itself a real, canonical path) that `request_path` (the raw
/// path of the request line, without the query) names; nullopt when refused or absent.
std::optional<std::filesystem::path> resolve_web_path(const std::filesystem::path& web_root,
                                                      std::string_view request_path);

}  // namespace tentacle::view
