#pragma once
/// \file command_log.hpp
/// A live session's commands.csv (view/live_stream.hpp, docs/viewer_protocol.md) read back, and its physics
/// commands replayed at their steps: `tentacle run SCENARIO --commands commands.csv` reproduces the live run's
/// directory bit for bit (timeseries.csv, shapes.csv, summary.json but its wall time).
///
/// The file: the header `step,t,command,value`, then one row per command in the order applied: step (integer >= 0,
/// non-decreasing), t (s, = step dt of the scenario), command and value:
///   pause, resume: empty;  step: n (integer >= 1);  speed: x (0.01..100);  lock, unlock: the segment (integer >= 1);
///   target: "kappa_theta kappa_q" (rad/m);  push: "fx fy fz" (N, world frame): space-separated numbers.
/// Pacing rows (pause, resume, step, speed) are read and checked but not replayed: they change no physics.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "tentacle/core/diagnostics.hpp"
#include "tentacle/sim/perturbation.hpp"
#include "tentacle/view/live_stream.hpp"

namespace tentacle::view {

struct LoggedCommand {
  long long step = 0;
  double t = 0.0;
  Command command;
  int line = 0;  ///< 1-based line of the file
};

/// The physics commands of `text` (read from `name`, which the messages cite). Every problem is one error
/// `NAME:LINE: what` (Diagnostics field "NAME:LINE", no value): a wrong header, a row without 4 fields, a bad step,
/// t or value, an unknown command, steps going back, a physics command at or after the run's last step
/// (m.total_steps: it could not take effect), a t that is not step dt (a log of another scenario). nullopt when any.
std::optional<std::vector<LoggedCommand>> parse_command_log(const std::string& text, const std::string& name,
                                                            const Model& m, Diagnostics& diags);
/// The same from a file (a file that cannot be read is one error naming it).
std::optional<std::vector<LoggedCommand>> read_command_log(const std::filesystem::path& file, const Model& m,
                                                           Diagnostics& diags);

/// Replays logged physics commands at their steps (the run loop's PerturbationSource, RunOptions::perturbation):
/// apply() applies every command whose step is d.step, in the file's order. A command that the run refuses (it was
/// applied in the live session, so the log and scenario do not belong together) throws std::runtime_error
/// "NAME:LINE: <command> at step N: <why>" (the run then ends, nothing published). No allocation for push, lock,
/// unlock.
class CommandReplay final : public PerturbationSource {
 public:
  CommandReplay(std::vector<LoggedCommand> commands, std::string name);
  void apply(const Model& m, Data& d) override;
  [[nodiscard]] std::size_t applied() const { return next_; }

 private:
  std::vector<LoggedCommand> commands_;
  std::string name_;
  std::size_t next_ = 0;
};

}  // namespace tentacle::view
