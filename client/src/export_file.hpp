#pragma once
// Where `fourpop export --output PATH` writes (docs/cli.md, export). A regular file (or a name
// that does not exist yet) is written through a temporary file created beside it and renamed over
// it only when the whole export succeeded, so a failed export never leaves a truncated file that
// looks complete, and never leaves the temporary behind. A character device or a FIFO (a
// terminal, /dev/null, a named pipe, /dev/stdout) is streamed to as it is: renaming over it
// would replace the special file. "-" (or no --output) is standard output. Anything else (a
// symbolic link to a regular file or to nothing, a directory, a block device, a socket) is
// refused with a CommandError(usage) naming --output.
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>

namespace fourpop::client {

// A std::streambuf over a file descriptor it owns (the temporary is created with O_EXCL and
// written through the same descriptor, so nobody can swap it for a link in between).
class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd);
  ~FdStreamBuf() override;
  FdStreamBuf(const FdStreamBuf&) = delete;
  FdStreamBuf& operator=(const FdStreamBuf&) = delete;
  int fd() const noexcept { return fd_; }
  // Flushes, then closes; false when a write or the close failed.
  bool close();

 protected:
  int_type overflow(int_type ch) override;
  std::streamsize xsputn(const char* data, std::streamsize count) override;
  int sync() override;

 private:
  bool write_all(const char* data, std::size_t count);
  int fd_;
  char buffer_[64 * 1024];
};

class ExportFile {
 public:
  // `path` empty or "-": `standard_output`. Throws CommandError (usage for a refused path,
  // failure when the file cannot be created).
  ExportFile(const std::string& path, std::ostream& standard_output);
  // Removes the temporary unless commit() succeeded.
  ~ExportFile();
  ExportFile(const ExportFile&) = delete;
  ExportFile& operator=(const ExportFile&) = delete;

  std::ostream& stream() { return *out_; }
  // Flushes; for a regular file also syncs it and renames the temporary over the path. Throws
  // CommandError(failure) and removes the temporary when any of that fails.
  void commit();
  // " to PATH", or "" for standard output: for the closing message.
  std::string destination() const;

 private:
  void discard() noexcept;

  std::string path_;       // as given; empty for standard output
  std::string temporary_;  // empty unless writing a regular file through a temporary
  int keep_mode_ = -1;     // an existing file's permission bits, kept by the replacement
  std::unique_ptr<FdStreamBuf> buffer_;
  std::unique_ptr<std::ostream> own_stream_;
  std::ostream* out_ = nullptr;
  bool committed_ = false;
};

}  // namespace fourpop::client
