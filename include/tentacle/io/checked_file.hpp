#pragma once
/// \file checked_file.hpp
/// A buffered output file whose every write is checked (docs/outputs_safety.md): fwrite, fflush, fsync and
/// fclose results are tested, and the first failure throws OutputError naming the file and the system's
/// reason (strerror), e.g. "cannot write o/timeseries.csv: No space left on device". A file is complete
/// only after close() returned: its bytes are then on the disk (fsync). The destructor of a file not
/// closed (after an exception) closes it without checks; its contents are then incomplete and the caller
/// discards them (io/output_directory.hpp removes the staging directory).

#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "tentacle/io/output_error.hpp"

namespace tentacle {

class CheckedFile {
 public:
  /// Creates (truncates) `path` for writing with a 64 KiB buffer. `display` is the name used in messages
  /// (default: the path). Throws OutputError("cannot create DISPLAY: REASON").
  explicit CheckedFile(const std::filesystem::path& path, std::string display = {});
  ~CheckedFile();
  CheckedFile(CheckedFile&& o) noexcept;
  CheckedFile& operator=(CheckedFile&&) = delete;
  CheckedFile(const CheckedFile&) = delete;
  CheckedFile& operator=(const CheckedFile&) = delete;

  /// Appends bytes. Throws OutputError("cannot write DISPLAY: REASON") on a short write.
  void write(std::string_view bytes);
  /// Any contiguous char buffer (std::string, fmt::memory_buffer, std::vector<char>).
  template <class Buffer>
  void write(const Buffer& b) {
    write(std::string_view(b.data(), b.size()));
  }
  /// Hands the buffered bytes to the system (fflush). Throws OutputError on failure.
  void flush();
  /// fflush, fsync, fclose, each checked. Throws OutputError; the file is closed afterwards either way.
  void close();

  [[nodiscard]] const std::string& display() const { return display_; }
  [[nodiscard]] bool is_open() const { return f_ != nullptr; }

 private:
  [[noreturn]] void fail(const char* what, int err);
  std::FILE* f_ = nullptr;
  std::string display_;
};

/// Writes a whole file through CheckedFile (create, write, close with fsync).
void write_file_checked(const std::filesystem::path& path, std::string_view bytes, std::string display = {});

}  // namespace tentacle
