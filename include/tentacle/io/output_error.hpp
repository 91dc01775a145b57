#pragma once
/// \file output_error.hpp
/// The error of an output that cannot be created, written or published (docs/outputs_safety.md).

#include <stdexcept>

namespace tentacle {

/// An output directory (or a file in it) cannot be created, written or published, or is refused (an earlier
/// run, another run holding it): the CLI's exit code 2. The message names the file and the system's reason.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace tentacle
