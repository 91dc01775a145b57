#include "tentacle/view/export_html.hpp"

#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace tentacle::view {

namespace fs = std::filesystem;

std::string base64_encode(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = b[i] << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

namespace {

std::string read_asset(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error(p.string() + ": cannot read the viewer's web asset");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// "</" -> "<\/" (valid in JSON strings and JavaScript alike; ends no script element early)
std::string script_safe(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string css_safe(const std::string& text) {
  std::string out = text;
  for (std::size_t at = 0; (at = out.find("</style", at)) != std::string::npos;) out.replace(at, 2, "<\\/"), at += 3;
  return out;
}

}  // namespace

std::string export_html(const fs::path& web_dir, const std::vector<RunAssets>& runs) {
  std::string html = read_asset(web_dir / "index.html");
  const std::string js = read_asset(web_dir / "viewer.js");
  const std::string css = read_asset(web_dir / "viewer.css");

  // the tags are found on the small index.html, with placeholders for the large texts (no regex over the bundle)
  const std::string kCss = "\x01tentacle-css\x01", kJs = "\x01tentacle-js\x01";
  // <link ... href="viewer.css" ...> -> <style>
  const std::regex link_re(R"(<link\b[^>]*href\s*=\s*["']?\.?/?viewer\.css["']?[^>]*>)", std::regex::icase);
  html = std::regex_replace(html, link_re, "<style>\n" + kCss + "\n</style>");
  // <script ... src="viewer.js" ...></script> -> the tag without src, holding the script
  const std::regex script_re(R"((<script\b[^>]*?)\s+src\s*=\s*["']?\.?/?viewer\.js["']?([^>]*>)\s*</script>)",
                             std::regex::icase);
  std::smatch m;
  if (std::regex_search(html, m, script_re)) {
    html = m.prefix().str() + m[1].str() + m[2].str() + "\n" + kJs + "\n</script>" + m.suffix().str();
  } else {
    // no script tag naming viewer.js: one at the end of the body
    const auto at = html.rfind("</body>");
    html.insert(at == std::string::npos ? html.size() : at, "<script type=\"module\">\n" + kJs + "\n</script>\n");
  }
  const auto head = html.find("</head>");
  if (head == std::string::npos) throw std::runtime_error((web_dir / "index.html").string() + ": no </head>");
  // the data, before </head>
  std::string data = "<script id=\"tentacle-data\" type=\"application/json\">{\"runs\":[";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i > 0) data += ',';
    data += "{\"meta\":" + script_safe(runs[i].meta_json) + ",\"frames_b64\":\"" + base64_encode(runs[i].frames) + "\"}";
  }
  data += "]}</script>\n";
  html.insert(head, data);
  const auto replace = [&html](const std::string& key, const std::string& text) {
    for (std::size_t at = 0; (at = html.find(key, at)) != std::string::npos; at += text.size())
      html.replace(at, key.size(), text);
  };
  replace(kCss, css_safe(css));
  replace(kJs, script_safe(js));
  return html;
}

}  // namespace tentacle::view
