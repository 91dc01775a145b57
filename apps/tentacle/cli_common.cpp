#include "cli_common.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <vector>

#include "tentacle/io/scenario_yaml.hpp"
#include "tentacle/scenario/validate.hpp"

namespace tentacle::cli {

std::optional<ScenarioSpec> load_valid_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  Diagnostics diags;
  ScenarioSpec spec = path.empty() ? parse_scenario(default_scenario_yaml(), overrides, diags)
                                   : load_scenario_file(path, overrides, diags);
  diags.append(validate(spec));  // every problem at once: the reader's and the rules' (validate.hpp)
  if (!diags.ok()) {
    std::cerr << "invalid scenario" << (path.empty() ? std::string(" (embedded default)") : " " + path) << ":\n";
    for (const auto& d : diags.items()) std::cerr << "  " << d.to_string() << "\n";
    std::cerr << diags.warnings_to_string();
    return std::nullopt;
  }
  std::cerr << diags.warnings_to_string();  // warnings: printed, the scenario stays valid (exit 0)
  return spec;
}

namespace {
std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}
}  // namespace

int run_plot_script(const std::string& run_dir) {
  namespace fs = std::filesystem;
  // TENTACLE_PLOT_SCRIPT overrides; else the installed copy beside this executable (PREFIX/bin/tentacle ->
  // PREFIX/share/tentacle/tentacle_plot.py), else the build tree's (build/python/, beside the built package
  // tentacle that the script imports)
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("TENTACLE_PLOT_SCRIPT")) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back((exe.parent_path().parent_path() / TENTACLE_PLOT_SCRIPT_RELATIVE).string());
  candidates.emplace_back(TENTACLE_PLOT_SCRIPT_BUILD);
  std::string script;
  for (const auto& c : candidates)
    if (fs::exists(c)) {
      script = c;
      break;
    }
  if (script.empty()) {
    std::cerr << "plot: the plotting script was not found (looked for " << candidates.back() << ")\n";
    return kExitFailed;
  }
  // Debian's interpreter has python3-matplotlib (scripts/install-deps.sh); another python3 on PATH may not
  const std::string python = fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
#ifdef TENTACLE_PLOT_PRELOAD
  // a sanitizer build: the extension tentacle._tentacle is built with ASan + UBSan, so the unsanitized
  // interpreter needs their runtimes preloaded; no leak check in it (CPython leaks by design)
  const std::string env = std::string("LD_PRELOAD=") + shell_quote(TENTACLE_PLOT_PRELOAD) +
                          " ASAN_OPTIONS=\"${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0\" ";
#else
  const std::string env;
#endif
  const std::string cmd = env + python + " " + shell_quote(script) + " " + shell_quote(run_dir);
  const int rc = std::system(cmd.c_str());
  if (rc == -1 || !WIFEXITED(rc)) return kExitFailed;
  // the script's 2 (not a run directory) is a usage error; anything else non-zero is a failure
  const int code = WEXITSTATUS(rc);
  return code == 0 ? kExitOk : (code == 2 ? kExitInvalid : kExitFailed);
}

}  // namespace tentacle::cli
