// tentacle check-gains: the gain certificates of Theorems 1 and 2 (control/check_gains.hpp).
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "tentacle/io/certificate_report.hpp"

namespace tentacle::cli {

int check_gains_command(const std::string& path, const std::vector<std::string>& sets, bool json,
                        std::optional<double> synth_gamma) {
  const auto spec = load_valid_scenario(path, sets);
  if (!spec) return kExitInvalid;
  if (synth_gamma && !(*synth_gamma > 0)) {
    std::cerr << "--synthesize = " << *synth_gamma << ": must be > 0 (a decay rate, 1/s)\n";
    return kExitInvalid;
  }
  const CheckGainsResult r = check_gains(*spec, synth_gamma);
  std::fputs((json ? certificate_to_json(r) : certificate_to_text(r)).c_str(), stdout);
  return check_gains_exit_status(r);
}

}  // namespace tentacle::cli
