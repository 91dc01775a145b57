#include "tentacle/io/output_directory.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <system_error>

namespace tentacle {

namespace fs = std::filesystem;

namespace {

std::string reason(int err) { return std::strerror(err); }

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

// a path for messages, without a leading "./"
std::string shown(const fs::path& p) {
  const std::string s = p.string();
  return starts_with(s, "./") ? s.substr(2) : s;
}

// fsync of a directory (its entries); filesystems without directory fsync (EINVAL) are accepted
void sync_directory(const fs::path& d) {
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw OutputError("cannot open directory " + shown(d) + " to sync it: " + reason(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL && err != EROFS) throw OutputError("cannot sync directory " + shown(d) + ": " + reason(err));
}

// what the lock file says about its holder ("pid 123, started 2026-01-01T00:00:00Z"), or ""
std::string read_holder(int fd) {
  char buf[256];
  const ssize_t n = ::pread(fd, buf, sizeof(buf) - 1, 0);
  if (n <= 0) return "";
  std::string s(buf, static_cast<std::size_t>(n));
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

// a short description of an earlier run in d, from its summary.json: `status "ok", t_end 4 s`
std::string describe_run(const fs::path& d) {
  std::ifstream in(d / "summary.json", std::ios::binary);
  if (!in) return "resolved.yaml, no summary.json";
  std::stringstream ss;
  ss << in.rdbuf();
  const auto j = nlohmann::json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("status")) return "summary.json unreadable";
  std::string s = "summary.json: status " + j["status"].dump();
  if (j.contains("t_end") && j["t_end"].is_number()) s += ", t_end " + j["t_end"].dump() + " s";
  return s;
}

}  // namespace

OutputDirectory::OutputDirectory(const fs::path& dir, bool force) : display_(dir.string()), force_(force) {
  if (dir.empty()) throw OutputError("the output directory is empty: expected a path");
  fs::path p = dir.lexically_normal();
  if (p.filename().empty()) p = p.parent_path();  // "o/" -> "o"
  if (p.filename().empty() || p.filename() == "." || p.filename() == "..") {
    std::error_code ec;
    p = fs::absolute(p, ec).lexically_normal();
    if (p.filename().empty()) p = p.parent_path();
  }
  std::error_code ec;
  if (fs::is_symlink(fs::symlink_status(p, ec))) {
    // a link to a directory: the run is staged and published beside the directory it names
    p = fs::canonical(p, ec);
    if (ec) throw OutputError(display_ + ": a symbolic link that names no directory (" + ec.message() + ")");
  }
  if (p.filename().empty() || p == p.root_path())
    throw OutputError(display_ + ": cannot be an output directory (expected a directory path with a name)");
  dir_ = p;
  name_ = p.filename().string();
  parent_ = p.has_parent_path() ? p.parent_path() : fs::path(".");
  lock_path_ = parent_ / ("." + name_ + ".lock");

  fs::create_directories(parent_, ec);
  if (ec) throw OutputError("cannot create directory " + shown(parent_) + " for " + display_ + ": " + ec.message());
  lock();
  try {
    check_target();
    make_staging();
  } catch (...) {
    unlock();
    throw;
  }
}

OutputDirectory::~OutputDirectory() {
  if (!published_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
  unlock();
}

void OutputDirectory::lock() {
  // open, lock, then check the path still names the locked inode (a finishing holder removes the file; a run
  // that opened it before the removal must not count the stale inode as the lock)
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0)
      throw OutputError("cannot create the lock file " + shown(lock_path_) + " of " + display_ + ": " + reason(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      if (err == EWOULDBLOCK) {
        const std::string holder = read_holder(fd);
        ::close(fd);
        throw OutputError(display_ + ": another tentacle run is writing this output directory (" +
                          (holder.empty() ? std::string("holder unknown") : holder) + "; lock " + shown(lock_path_) +
                          "); wait for it to end or choose another output directory");
      }
      ::close(fd);
      throw OutputError("cannot lock " + shown(lock_path_) + " of " + display_ + ": " + reason(err));
    }
    struct stat held {}, now {};
    if (::fstat(fd, &held) == 0 && ::stat(lock_path_.c_str(), &now) == 0 && held.st_ino == now.st_ino &&
        held.st_dev == now.st_dev) {
      lock_fd_ = fd;
      break;
    }
    ::close(fd);  // the holder removed the file between our open and our lock: take the new one
  }
  if (lock_fd_ < 0) throw OutputError("cannot lock " + shown(lock_path_) + " of " + display_ + ": the lock file keeps changing");
  // who holds it (read by a refused second run); informative only, so a failure here is not an error
  char when[32] = "";
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  if (::gmtime_r(&t, &tm) != nullptr) std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%SZ", &tm);
  const std::string info = "pid " + std::to_string(::getpid()) + ", started " + when + "\n";
  if (::ftruncate(lock_fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(lock_fd_, info.data(), info.size(), 0);
  }
}

void OutputDirectory::unlock() noexcept {
  if (lock_fd_ < 0) return;
  ::unlink(lock_path_.c_str());  // while still holding it (see lock())
  ::close(lock_fd_);
  lock_fd_ = -1;
}

void OutputDirectory::check_target() {
  std::error_code ec;
  const auto st = fs::symlink_status(dir_, ec);
  if (ec && ec != std::errc::no_such_file_or_directory)
    throw OutputError("cannot inspect " + display_ + ": " + ec.message());
  if (!fs::exists(st)) return;
  if (!fs::is_directory(st))
    throw OutputError(display_ + ": exists and is not a directory; refusing to replace it (choose another output directory)");
  const bool empty = fs::is_empty(dir_, ec);
  if (ec) throw OutputError("cannot read " + display_ + ": " + ec.message());
  if (empty) return;
  const bool is_run = fs::exists(dir_ / "summary.json") || fs::exists(dir_ / "resolved.yaml");
  if (!is_run)
    throw OutputError(display_ + ": exists, is not empty and holds no tentacle run (no summary.json or resolved.yaml); "
                                 "refusing to write into it, even with --force (choose another output directory)");
  if (!force_)
    throw OutputError(display_ + ": holds the files of an earlier run (" + describe_run(dir_) +
                      "); use --force to replace it, or choose another output directory");
  replace_ = true;
}

void OutputDirectory::make_staging() {
  // leftovers of runs killed before they published or finished replacing (no run holds them: we hold the lock)
  std::error_code ec;
  const std::string stage_prefix = "." + name_ + ".staging-", old_prefix = "." + name_ + ".old-";
  for (fs::directory_iterator it(parent_, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (starts_with(n, stage_prefix) || starts_with(n, old_prefix)) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
  for (int k = 0; k < 1000; ++k) {
    const fs::path s = parent_ / (stage_prefix + std::to_string(::getpid()) + "-" + std::to_string(k));
    if (::mkdir(s.c_str(), 0777) == 0) {  // 0777 & ~umask, like any directory the user creates
      staging_ = s;
      return;
    }
    if (errno != EEXIST)
      throw OutputError("cannot create the staging directory " + shown(s) + " of " + display_ + ": " + reason(errno));
  }
  throw OutputError("cannot create a staging directory for " + display_ + " in " + shown(parent_));
}

CheckedFile OutputDirectory::open(const std::string& name) const {
  if (published_ || staging_.empty())
    throw std::logic_error("OutputDirectory::open(" + name + "): expected an unpublished directory, got published");
  return CheckedFile(staging_ / name, (fs::path(display_) / name).string());
}

void OutputDirectory::publish() {
  if (published_) throw std::logic_error("OutputDirectory::publish: expected an unpublished directory, got published");
  sync_directory(staging_);
  if (!replace_) {
    if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
      const int err = errno;
      throw OutputError("cannot publish " + display_ + " (rename from " + shown(staging_) + "): " + reason(err) +
                        (err == ENOTEMPTY || err == EEXIST ? " (files appeared in it during the run)" : ""));
    }
  } else if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, dir_.c_str(), RENAME_EXCHANGE) == 0) {
    // staging_ now holds the earlier run
    std::error_code ec;
    fs::remove_all(staging_, ec);
  } else if (errno == ENOENT && ::rename(staging_.c_str(), dir_.c_str()) == 0) {
    // the earlier run was removed during the run: nothing to replace
  } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {
    // no atomic exchange on this filesystem: move the earlier run aside, then the new one in
    const fs::path old = parent_ / ("." + name_ + ".old-" + std::to_string(::getpid()));
    if (::rename(dir_.c_str(), old.c_str()) != 0)
      throw OutputError("cannot move the earlier run " + display_ + " aside: " + reason(errno));
    if (::rename(staging_.c_str(), dir_.c_str()) != 0) {
      const int err = errno;
      ::rename(old.c_str(), dir_.c_str());
      throw OutputError("cannot publish " + display_ + ": " + reason(err));
    }
    std::error_code ec;
    fs::remove_all(old, ec);
  } else {
    throw OutputError("cannot publish " + display_ + " (exchange with the earlier run): " + reason(errno));
  }
  published_ = true;
  staging_.clear();
  // the new entry of PARENT on the disk; DIR is published already, so a failure here is not reported
  try {
    sync_directory(parent_);
  } catch (const OutputError&) {
  }
}

}  // namespace tentacle
