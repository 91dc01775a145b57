#include "cli_common.hpp"

#include <cstdlib>
#include <filesystem>
#include <iostream>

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
    return std::nullopt;
  }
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
  // TENTACLE_PLOT_SCRIPT overrides; else the source tree's copy (build tree runs), else the installed one
  std::string script;
  if (const char* env = std::getenv("TENTACLE_PLOT_SCRIPT")) script = env;
  else if (fs::exists(TENTACLE_PLOT_SCRIPT_BUILD)) script = TENTACLE_PLOT_SCRIPT_BUILD;
  else script = TENTACLE_PLOT_SCRIPT_INSTALL;
  if (!fs::exists(script)) {
    std::cerr << "plot: the plotting script was not found (" << script << ")\n";
    return kExitInvalid;
  }
  const std::string cmd = "python3 " + shell_quote(script) + " " + shell_quote(run_dir);
  const int rc = std::system(cmd.c_str());
  if (rc == -1) return kExitFailed;
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : kExitFailed;
}

}  // namespace tentacle::cli
