#pragma once
/// \file export_html.hpp
/// One self-contained HTML page of recorded runs (`tentacle view RUN_DIR... --export FILE.html`): the bundle's
/// index.html with viewer.css and viewer.js inlined and the runs' data embedded, to open from disk.
///
/// In index.html: every `<link ... href="viewer.css" ...>` becomes `<style>CSS</style>`; every
/// `<script ... src="viewer.js" ...></script>` becomes the same tag without `src` holding the script; and just
/// before `</head>` comes
///
///   <script id="tentacle-data" type="application/json">{"runs":[{"meta":{...},"frames_b64":"..."}]}</script>
///
/// (meta as served by /api/runs/<id>/meta, frames_b64 the base64 of /api/runs/<id>/frames; "</" is written "<\/"
/// inside both scripts). The front end reads that element when present instead of fetching /api/.

#include <filesystem>
#include <string>
#include <vector>

#include "tentacle/view/run_reader.hpp"

namespace tentacle::view {

/// Standard base64 (RFC 4648, with '=' padding).
std::string base64_encode(const std::string& bytes);

/// The page; throws std::runtime_error naming the file when web_dir's index.html, viewer.js or viewer.css cannot be
/// read or index.html has no </head>.
std::string export_html(const std::filesystem::path& web_dir, const std::vector<RunAssets>& runs);

}  // namespace tentacle::view
