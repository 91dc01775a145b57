#include "tentacle/io/checked_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace tentacle {

CheckedFile::CheckedFile(const std::filesystem::path& path, std::string display)
    : display_(display.empty() ? path.string() : std::move(display)) {
  f_ = std::fopen(path.c_str(), "wb");
  if (f_ == nullptr) throw OutputError("cannot create " + display_ + ": " + std::strerror(errno));
  std::setvbuf(f_, nullptr, _IOFBF, 1 << 16);
}

CheckedFile::~CheckedFile() {
  if (f_ != nullptr) std::fclose(f_);  // after a failure: the contents are discarded by the caller
}

CheckedFile::CheckedFile(CheckedFile&& o) noexcept : f_(std::exchange(o.f_, nullptr)), display_(std::move(o.display_)) {}

void CheckedFile::fail(const char* what, int err) {
  // close now (unchecked) so that nothing more is written to a file already known to be incomplete
  if (f_ != nullptr) std::fclose(f_);
  f_ = nullptr;
  throw OutputError(std::string(what) + " " + display_ + ": " + std::strerror(err));
}

void CheckedFile::write(std::string_view bytes) {
  if (f_ == nullptr) throw std::logic_error("CheckedFile::write: expected an open file, got " + display_ + " closed");
  if (bytes.empty()) return;
  errno = 0;
  if (std::fwrite(bytes.data(), 1, bytes.size(), f_) != bytes.size()) fail("cannot write", errno != 0 ? errno : EIO);
}

void CheckedFile::flush() {
  if (f_ == nullptr) throw std::logic_error("CheckedFile::flush: expected an open file, got " + display_ + " closed");
  errno = 0;
  if (std::fflush(f_) != 0) fail("cannot write", errno != 0 ? errno : EIO);
}

void CheckedFile::close() {
  if (f_ == nullptr) throw std::logic_error("CheckedFile::close: expected an open file, got " + display_ + " closed");
  errno = 0;
  if (std::fflush(f_) != 0) fail("cannot write", errno != 0 ? errno : EIO);
  if (::fsync(::fileno(f_)) != 0 && errno != EINVAL && errno != EROFS) fail("cannot write", errno);  // EINVAL: no fsync
  std::FILE* f = std::exchange(f_, nullptr);
  errno = 0;
  if (std::fclose(f) != 0) throw OutputError("cannot close " + display_ + ": " + std::strerror(errno != 0 ? errno : EIO));
}

void write_file_checked(const std::filesystem::path& path, std::string_view bytes, std::string display) {
  CheckedFile f(path, std::move(display));
  f.write(bytes);
  f.close();
}

}  // namespace tentacle
