// commands.csv read back and replayed (view/command_log.hpp).
#include "tentacle/view/command_log.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tentacle/sim/simulation.hpp"

namespace tentacle::view {

namespace {

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end && std::isfinite(out);
}

bool parse_integer(const std::string& s, long long& out) {
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  return r.ec == std::errc() && r.ptr == end;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool command_of(const std::string& name, CommandKind& k) {
  for (int i = 0; i <= static_cast<int>(CommandKind::kUnlock); ++i)
    if (name == command_name(static_cast<CommandKind>(i))) {
      k = static_cast<CommandKind>(i);
      return true;
    }
  return false;
}

}  // namespace

std::optional<std::vector<LoggedCommand>> parse_command_log(const std::string& text, const std::string& name,
                                                            const Model& m, Diagnostics& diags) {
  const std::size_t before = diags.items().size();
  std::vector<LoggedCommand> out;
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  long long last_step = 0;
  const double dt = m.spec.integrator.dt;
  const auto at = [&](int l) { return name + ":" + std::to_string(l); };
  bool header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (lineno == 1) {
      header = true;
      if (line != "step,t,command,value")
        diags.add(at(1), "", "the header must be step,t,command,value, got '" + line + "'");
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line, ',');
    if (f.size() != 4) {
      diags.add(at(lineno), "", "a row has 4 fields (step,t,command,value), got " + std::to_string(f.size()));
      continue;
    }
    LoggedCommand c;
    c.line = lineno;
    bool good = true;
    const bool step_ok = parse_integer(f[0], c.step) && c.step >= 0;
    if (!step_ok) {
      diags.add(at(lineno), "", "step = '" + f[0] + "': must be an integer >= 0");
      good = false;
    } else if (c.step < last_step) {
      diags.add(at(lineno), "", "step = " + f[0] + ": steps must not go back (the previous row has " +
                                    std::to_string(last_step) + ")");
      good = false;
    }
    if (!parse_double(f[1], c.t)) {
      diags.add(at(lineno), "", "t = '" + f[1] + "': must be a finite number (s)");
      good = false;
    }
    if (!command_of(f[2], c.command.kind)) {
      diags.add(at(lineno), "", "command = '" + f[2] +
                                    "': must be one of pause, resume, step, speed, target, push, lock, unlock");
      if (step_ok) last_step = std::max(last_step, c.step);
      continue;
    }
    const CommandKind k = c.command.kind;
    const std::string cmd = f[2];
    const std::vector<std::string> parts = f[3].empty() ? std::vector<std::string>{} : split(f[3], ' ');
    switch (k) {
      case CommandKind::kPause:
      case CommandKind::kResume:
        if (!f[3].empty()) {
          diags.add(at(lineno), "", cmd + ": value must be empty, got '" + f[3] + "'");
          good = false;
        }
        break;
      case CommandKind::kStep:
      case CommandKind::kSpeed:
      case CommandKind::kLock:
      case CommandKind::kUnlock: {
        const bool speed = k == CommandKind::kSpeed;
        long long n = 0;
        double x = 0.0;
        const bool ok = speed ? parse_double(f[3], x) && x >= 0.01 && x <= 100.0 : parse_integer(f[3], n) && n >= 1;
        if (!ok) {
          diags.add(at(lineno), "", cmd + ": value = '" + f[3] + "': must be " +
                                        (speed ? "a number in 0.01..100"
                                               : k == CommandKind::kStep ? "an integer >= 1" : "a segment, an integer >= 1"));
          good = false;
        }
        c.command.value = speed ? x : static_cast<double>(n);
        break;
      }
      case CommandKind::kTarget:
      case CommandKind::kPush: {
        const std::size_t want = k == CommandKind::kPush ? 3 : 2;
        bool ok = parts.size() == want;
        for (std::size_t i = 0; ok && i < want; ++i) ok = parse_double(parts[i], c.command.vec[i]);
        if (!ok) {
          diags.add(at(lineno), "", cmd + ": value = '" + f[3] + "': must be " +
                                        (k == CommandKind::kPush ? "\"fx fy fz\" (N)" : "\"kappa_theta kappa_q\" (rad/m)") +
                                        ", space-separated finite numbers");
          good = false;
        }
        break;
      }
    }
    if (good && std::abs(c.t - static_cast<double>(c.step) * dt) > 1e-9 * std::max(1.0, std::abs(c.t))) {
      diags.add(at(lineno), "", "t = " + f[1] + " is not step " + f[0] + " times integrator.dt = " + format_number(dt) +
                                    " s: a log of another scenario?");
      good = false;
    }
    if (good && is_physics(k) && c.step >= m.total_steps) {
      diags.add(at(lineno), "", cmd + " at step " + f[0] + ": the run has " + std::to_string(m.total_steps) +
                                    " steps; a command takes effect in the step after its own, so it must be < " +
                                    std::to_string(m.total_steps));
      good = false;
    }
    if (step_ok) last_step = std::max(last_step, c.step);
    if (good && is_physics(k)) out.push_back(c);
  }
  if (!header) diags.add(at(1), "", "the file is empty (the header step,t,command,value is missing)");
  if (diags.items().size() != before) return std::nullopt;
  return out;
}

std::optional<std::vector<LoggedCommand>> read_command_log(const std::filesystem::path& file, const Model& m,
                                                           Diagnostics& diags) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    diags.add("--commands", file.string(), "cannot read the file");
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parse_command_log(text.str(), file.string(), m, diags);
}

CommandReplay::CommandReplay(std::vector<LoggedCommand> commands, std::string name)
    : commands_(std::move(commands)), name_(std::move(name)) {}

void CommandReplay::apply(const Model& m, Data& d) {
  while (next_ < commands_.size() && commands_[next_].step <= static_cast<long long>(d.step)) {
    const LoggedCommand& c = commands_[next_++];
    const PerturbResult r = c.step == static_cast<long long>(d.step)
                                ? apply_physics(m, d, c.command)
                                : PerturbResult{false, "the run passed that step without stopping (a missed step)"};
    if (!r.ok) [[unlikely]]
      throw std::runtime_error(name_ + ":" + std::to_string(c.line) + ": " + command_name(c.command.kind) +
                               " at step " + std::to_string(c.step) + ": " + r.message);
  }
}

}  // namespace tentacle::view
