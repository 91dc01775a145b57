#include "tentacle/view/path_guard.hpp"

#include <cctype>
#include <string>
#include <system_error>

namespace tentacle::view {

namespace fs = std::filesystem;

namespace {
int hex(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}
}  // namespace

std::optional<fs::path> resolve_web_path(const fs::path& web_root, std::string_view raw) {
  if (raw.empty() || raw.front() != '/') return std::nullopt;  // absolute-form or relative URIs
  // decode, refusing escapes of the separators and of '.', and every control character
  std::string path;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    char c = raw[i];
    if (c == '%') {
      if (i + 2 >= raw.size()) return std::nullopt;
      const int h = hex(raw[i + 1]), l = hex(raw[i + 2]);
      if (h < 0 || l < 0) return std::nullopt;
      c = static_cast<char>(h * 16 + l);
      if (c == '.' || c == '/' || c == '\\' || c == '\0') return std::nullopt;
      i += 2;
    }
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f || c == '\\') return std::nullopt;
    path += c;
  }
  if (path == "/") path = "/index.html";
  // segments: no empty (//), '.' or '..' segment
  fs::path rel;
  std::size_t start = 1;
  while (start <= path.size()) {
    std::size_t end = path.find('/', start);
    if (end == std::string::npos) end = path.size();
    const std::string seg = path.substr(start, end - start);
    if (seg.empty() || seg == "." || seg == "..") return std::nullopt;
    rel /= seg;
    start = end + 1;
  }
  std::error_code ec;
  const fs::path real = fs::canonical(web_root / rel, ec);
  if (ec) return std::nullopt;
  // inside the root: the root's components are a prefix of the file's
  auto r = web_root.begin(), f = real.begin();
  for (; r != web_root.end(); ++r, ++f)
    if (f == real.end() || *r != *f) return std::nullopt;
  if (f == real.end()) return std::nullopt;  // the root itself
  if (!fs::is_regular_file(real, ec)) return std::nullopt;
  return real;
}

}  // namespace tentacle::view
