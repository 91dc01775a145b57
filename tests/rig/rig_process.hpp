#pragma once
// Helpers of the end-to-end rig tests: `tentacle rig serve` as a background process (its port read from the line it
// prints), the runtime as a foreground `tentacle rig control`, and the scenario the tests share (the paper's
// Section 6 experiment on the vertebra chain, shortened).
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <regex>
#include <thread>

#include "cli/cli_util.hpp"

namespace tentacle::test {

/// `tentacle ARGS...` started in the background in `cwd` (stdout and stderr to files there).
class Background {
 public:
  Background(const fs::path& cwd, const std::vector<std::string>& args, const std::string& name)
      : out_(cwd / (name + ".stdout")), err_(cwd / (name + ".stderr")) {
    pid_ = fork();
    if (pid_ == 0) {
      if (chdir(cwd.c_str()) != 0) _exit(127);
      const int o = open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int in = open("/dev/null", O_RDONLY);
      dup2(o, 1);
      dup2(e, 2);
      dup2(in, 0);
      std::vector<char*> argv;
      std::string exe = TENTACLE_CLI;
      argv.push_back(exe.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
  }
  ~Background() {
    if (pid_ > 0 && !reaped_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  Background(const Background&) = delete;
  Background& operator=(const Background&) = delete;
  [[nodiscard]] pid_t pid() const { return pid_; }
  /// The port of "listening on udp://0.0.0.0:PORT" on stdout, waiting up to `seconds`; 0 if it never came.
  int port(double seconds = 20.0) const {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    const std::regex re("listening on udp://0\\.0\\.0\\.0:([0-9]+)");
    while (std::chrono::steady_clock::now() < until) {
      std::smatch mm;
      const std::string text = fs::exists(out_) ? read_text(out_.string()) : std::string();
      if (std::regex_search(text, mm, re)) return std::stoi(mm[1]);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return 0;
  }
  /// Waits up to `seconds` for the exit; its code (128 + signal for a signal), -1 when it had to be killed.
  int wait(double seconds = 120.0) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    while (std::chrono::steady_clock::now() < until) {
      const pid_t r = waitpid(pid_, &status, WNOHANG);
      if (r == pid_) {
        reaped_ = true;
        if (WIFEXITED(status)) return WEXITSTATUS(status);
        if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
        return -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    reaped_ = true;
    return -1;
  }
  [[nodiscard]] std::string err() const { return fs::exists(err_) ? read_text(err_.string()) : std::string(); }
  [[nodiscard]] std::string out() const { return fs::exists(out_) ? read_text(out_.string()) : std::string(); }

 private:
  fs::path out_, err_;
  pid_t pid_ = -1;
  bool reaped_ = false;
};

inline std::string experiment() { return std::string(TENTACLE_SOURCE_DIR) + "/scenarios/paper/experiment.yaml"; }

/// The experiment's three phases (step 1, lock, step 2) shortened to d1, d2, d3 seconds.
inline std::vector<std::string> experiment_sets(const std::string& d1, const std::string& d2, const std::string& d3) {
  return {"--set", "phases[0].duration=" + d1, "--set", "phases[1].duration=" + d2, "--set",
          "phases[2].duration=" + d3, "--set", "output.snapshots=[0.0]"};
}

/// The rows of a CSV keyed by their `t` cell (as written).
inline std::map<std::string, std::size_t> rows_by_time(const Csv& c) {
  std::map<std::string, std::size_t> m;
  for (std::size_t i = 0; i < c.rows.size(); ++i) m[c.rows[i][static_cast<std::size_t>(c.column("t"))]] = i;
  return m;
}

}  // namespace tentacle::test
