#pragma once
/// \file output_directory.hpp
/// An output directory DIR that readers never see half-written and two runs never share
/// (docs/outputs_safety.md). With PARENT the directory holding DIR and NAME its last component (a DIR that is
/// a symbolic link is followed: PARENT and NAME are those of the directory it names):
///
///   lock     PARENT/.NAME.lock, flock(LOCK_EX | LOCK_NB), taken by the constructor and held until the
///            object dies (the whole run and the publish). A second run on the same DIR is refused at once
///            (OutputError naming the holder: its pid and start time, written into the lock file). The lock
///            file is removed on release (the inode is re-checked after locking, so removal cannot let two
///            runs in).
///   refuse   DIR must be absent, an empty directory, or (with `force`) a directory holding an earlier run
///            (its summary.json or resolved.yaml). Anything else is refused with OutputError, before the run:
///            an earlier run without `force`, a file, a directory holding other files even with `force`
///            (so `--force` can never delete a directory that is not a run's).
///   staging  PARENT/.NAME.staging-PID-N, a fresh directory on the same filesystem; every file of the run
///            is written there (open()). Leftovers of a killed run (.NAME.staging-*, .NAME.old-*) are removed
///            under the lock.
///   publish  fsync of the staging directory, then rename(staging, DIR) (DIR absent or empty) or, replacing
///            an earlier run, an atomic exchange (renameat2 RENAME_EXCHANGE; a two-rename fallback where the
///            filesystem lacks it) and the old run removed; then fsync(PARENT). A reader sees the earlier run
///            or the new complete one, never a mix.
///   discard  an object destroyed without publish() (an exception: a failed write, a refused publish)
///            removes its staging directory: DIR is left exactly as it was before the run.
///
/// Errors are OutputError with the path and strerror. Not thread-safe; one object per run.

#include <filesystem>
#include <string>

#include "tentacle/io/checked_file.hpp"

namespace tentacle {

class OutputDirectory {
 public:
  /// Creates PARENT if needed, takes the lock, checks DIR (refuse or force), creates the staging directory.
  OutputDirectory(const std::filesystem::path& dir, bool force);
  ~OutputDirectory();
  OutputDirectory(const OutputDirectory&) = delete;
  OutputDirectory& operator=(const OutputDirectory&) = delete;

  /// DIR as given (for messages).
  [[nodiscard]] const std::string& display() const { return display_; }
  /// The staging directory (before publish()).
  [[nodiscard]] const std::filesystem::path& staging() const { return staging_; }
  /// Creates staging/NAME for writing; messages name it DIR/NAME.
  [[nodiscard]] CheckedFile open(const std::string& name) const;
  /// Publishes the staging directory as DIR (see above). Throws OutputError; the staging directory is then
  /// removed and DIR is as it was.
  void publish();
  /// True after a successful publish().
  [[nodiscard]] bool published() const { return published_; }

 private:
  void lock();
  void check_target();
  void make_staging();
  void unlock() noexcept;

  std::string display_;
  std::filesystem::path dir_;      // absolute or relative, normalised, with a last component
  std::filesystem::path parent_;
  std::string name_;
  std::filesystem::path lock_path_;
  std::filesystem::path staging_;
  int lock_fd_ = -1;
  bool force_ = false;
  bool replace_ = false;  // DIR holds an earlier run that publish() replaces (force)
  bool published_ = false;
};

}  // namespace tentacle
