#include "export_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

#include "exit_codes.hpp"

namespace fourpop::client {
namespace {

std::string in_quotes(const std::string& path) {
  return "'" + path + "'";
}

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
  throw CommandError(ExitCode::usage,
                     "--output: " + in_quotes(path) + " is " + what +
                         "; export writes a regular file (replaced whole when the export "
                         "succeeds), a character device or a FIFO, or '-' for standard output");
}

[[noreturn]] void fail(const std::string& what, int error) {
  throw CommandError(ExitCode::failure, "--output: " + what + ": " + std::strerror(error));
}

bool streamable(mode_t mode) {
  return S_ISCHR(mode) || S_ISFIFO(mode);
}

// Opens a special file for writing as it is (no O_CREAT, no truncation, no rename).
int open_special(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) fail("cannot open " + in_quotes(path) + " for writing", errno);
  return fd;
}

// A new file beside `path` that nobody else can have opened: O_EXCL on a random name, mode 0666
// less the umask, as a plain create would give.
int create_temporary(const std::filesystem::path& path, std::string& temporary) {
  const std::filesystem::path directory =
      path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  std::random_device entropy;
  for (int attempt = 0; attempt < 100; ++attempt) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "%08x", static_cast<unsigned>(entropy()));
    const std::string candidate =
        (directory / ("." + path.filename().string() + "." + suffix + ".partial")).string();
    const int fd = ::open(candidate.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      temporary = candidate;
      return fd;
    }
    if (errno != EEXIST)
      fail("cannot create a temporary file in " + in_quotes(directory.string()), errno);
  }
  fail("cannot create a temporary file in " + in_quotes(directory.string()), EEXIST);
}

}  // namespace

FdStreamBuf::FdStreamBuf(int fd) : fd_(fd) {
  setp(buffer_, buffer_ + sizeof buffer_);
}

FdStreamBuf::~FdStreamBuf() {
  if (fd_ >= 0) ::close(fd_);
}

bool FdStreamBuf::write_all(const char* data, std::size_t count) {
  while (count > 0) {
    const ssize_t written = ::write(fd_, data, count);
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    data += written;
    count -= static_cast<std::size_t>(written);
  }
  return true;
}

int FdStreamBuf::sync() {
  const bool ok = write_all(pbase(), static_cast<std::size_t>(pptr() - pbase()));
  setp(buffer_, buffer_ + sizeof buffer_);
  return ok ? 0 : -1;
}

FdStreamBuf::int_type FdStreamBuf::overflow(int_type ch) {
  if (sync() != 0) return traits_type::eof();
  if (!traits_type::eq_int_type(ch, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
  }
  return traits_type::not_eof(ch);
}

std::streamsize FdStreamBuf::xsputn(const char* data, std::streamsize count) {
  if (count <= epptr() - pptr()) {
    std::memcpy(pptr(), data, static_cast<std::size_t>(count));
    pbump(static_cast<int>(count));
    return count;
  }
  if (sync() != 0) return 0;
  if (count < static_cast<std::streamsize>(sizeof buffer_)) {
    std::memcpy(pptr(), data, static_cast<std::size_t>(count));
    pbump(static_cast<int>(count));
    return count;
  }
  return write_all(data, static_cast<std::size_t>(count)) ? count : 0;
}

bool FdStreamBuf::close() {
  const bool flushed = sync() == 0;
  const bool closed = ::close(fd_) == 0;
  fd_ = -1;
  return flushed && closed;
}

ExportFile::ExportFile(const std::string& path, std::ostream& standard_output) {
  if (path.empty() || path == "-") {
    out_ = &standard_output;
    return;
  }
  path_ = path;
  int fd = -1;
  struct stat entry {};
  if (::lstat(path.c_str(), &entry) == 0) {
    if (S_ISLNK(entry.st_mode)) {
      struct stat target {};
      // A link to a terminal or a pipe (/dev/stdout, /dev/fd/N) is written through; a link to a
      // file would become a file itself when renamed over, so it is refused.
      if (::stat(path.c_str(), &target) != 0 || !streamable(target.st_mode))
        refuse(path, "a symbolic link (name the file it points to)");
      fd = open_special(path);
    } else if (streamable(entry.st_mode)) {
      fd = open_special(path);
    } else if (S_ISDIR(entry.st_mode)) {
      refuse(path, "a directory");
    } else if (S_ISREG(entry.st_mode)) {
      keep_mode_ = static_cast<int>(entry.st_mode & 07777);
    } else {
      refuse(path, S_ISBLK(entry.st_mode) ? "a block device" : "a socket or other special file");
    }
  } else if (errno != ENOENT) {
    fail("cannot examine " + in_quotes(path), errno);
  }
  if (fd < 0) fd = create_temporary(path, temporary_);
  buffer_ = std::make_unique<FdStreamBuf>(fd);
  own_stream_ = std::make_unique<std::ostream>(buffer_.get());
  out_ = own_stream_.get();
}

ExportFile::~ExportFile() {
  if (!committed_) discard();
}

void ExportFile::discard() noexcept {
  if (buffer_ && buffer_->fd() >= 0) buffer_->close();
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  temporary_.clear();
}

void ExportFile::commit() {
  out_->flush();
  if (!*out_) {
    discard();
    throw CommandError(ExitCode::failure,
                       path_.empty() ? std::string("writing to standard output failed")
                                     : "--output: writing " + in_quotes(path_) + " failed");
  }
  if (!buffer_) {
    committed_ = true;
    return;
  }
  if (!temporary_.empty()) {
    // Keep an existing file's permissions; make the data durable before the name points at it.
    if (keep_mode_ >= 0 && ::fchmod(buffer_->fd(), static_cast<mode_t>(keep_mode_)) != 0) {
      const int error = errno;
      discard();
      fail("cannot set the permissions of " + in_quotes(temporary_), error);
    }
    if (::fsync(buffer_->fd()) != 0) {
      const int error = errno;
      discard();
      fail("cannot sync " + in_quotes(path_), error);
    }
  }
  if (!buffer_->close()) {
    const int error = errno;
    discard();
    fail("writing " + in_quotes(path_) + " failed", error);
  }
  if (!temporary_.empty() && std::rename(temporary_.c_str(), path_.c_str()) != 0) {
    const int error = errno;
    const std::string from = temporary_;
    discard();
    fail("cannot rename " + in_quotes(from) + " to " + in_quotes(path_), error);
  }
  temporary_.clear();
  committed_ = true;
}

std::string ExportFile::destination() const {
  return path_.empty() ? std::string() : " to " + path_;
}

}  // namespace fourpop::client
