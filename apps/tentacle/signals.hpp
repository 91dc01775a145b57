#pragma once
// SIGINT and SIGTERM during `tentacle run` (docs/outputs_safety.md): the handler only stores into lock-free
// atomics (async-signal-safe); the run loop reads the flag before every step and ends the run as
// `interrupted` at that step boundary. The handler is installed with SA_RESETHAND: a second signal of the same
// kind gets the default action and kills the process at once (nothing is published then; the next run on the same
// output directory removes the staging leftovers). A signal that was ignored when the process started (a
// non-interactive shell's `tentacle run &` ignores SIGINT) stays ignored, as Unix programs do.
#include <atomic>

namespace tentacle::cli {

/// Installs the handler for SIGINT and SIGTERM; returns the flag it sets (the same object every call).
const std::atomic<bool>& install_stop_handlers();

/// The first signal received (SIGINT or SIGTERM), 0 if none.
int stop_signal();

/// The exit code of a run ended by signal `sig`: 128 + sig (130 for SIGINT, 143 for SIGTERM), the shell's
/// convention for a process ended by that signal.
constexpr int interrupted_exit_code(int sig) { return 128 + sig; }

/// "SIGINT", "SIGTERM" or "a signal".
const char* signal_name(int sig);

}  // namespace tentacle::cli
