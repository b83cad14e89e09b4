#include "catalogue/catalogue_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "job/job.hpp"

namespace fourpop::catalogue {
namespace {

constexpr std::size_t kMaxRecordBytes = 512;

// What the lock file says about its holder, as one printable line (the file is anyone's to
// write, so its bytes are not trusted into a message).
std::string read_record(int fd) {
  char buffer[kMaxRecordBytes];
  const ssize_t n = pread(fd, buffer, sizeof buffer, 0);
  std::string record;
  for (ssize_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(buffer[i]);
    if (c == '\n') break;
    record += c < 0x20 || c >= 0x7f ? '?' : static_cast<char>(c);
  }
  return record;
}

std::string system_reason() {
  return std::strerror(errno);
}

}  // namespace

std::string CatalogueLock::lock_path_for(const std::string& catalogue_path) {
  namespace fs = std::filesystem;
  fs::path path = fs::absolute(catalogue_path);
  // weakly_canonical keeps a dangling link as it is, but SQLite creates the catalogue at the
  // link's target: follow the last component by hand (at most as deep as the kernel would).
  for (int depth = 0; depth < 40 && fs::is_symlink(path); ++depth) {
    const fs::path target = fs::read_symlink(path);
    path = target.is_absolute() ? target : path.parent_path() / target;
  }
  return fs::weakly_canonical(path).string() + ".lock";
}

CatalogueLock::CatalogueLock(const std::string& catalogue_path, const std::string& holder)
    : path_(lock_path_for(catalogue_path)), started_(server::utc_now()) {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd_ < 0)
    throw std::runtime_error("cannot open the catalogue lock file " + path_ + ": " +
                             system_reason());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    std::string record = read_record(fd_);
    ::close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK) {
      errno = error;
      throw std::runtime_error("cannot lock the catalogue lock file " + path_ + ": " +
                               system_reason());
    }
    if (record.empty()) record = "its pid is not recorded yet";
    throw std::runtime_error("catalogue " + catalogue_path + " is in use by another fourpopd (" +
                             record + "): one daemon per catalogue; stop it first (lock file " +
                             path_ + ")");
  }
  describe_holder(holder);
}

CatalogueLock::~CatalogueLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the lock
}

void CatalogueLock::describe_holder(const std::string& holder) {
  std::string record = "pid " + std::to_string(::getpid()) + ", " + holder + ", since " + started_;
  if (record.size() > kMaxRecordBytes - 1) record.resize(kMaxRecordBytes - 1);
  record += '\n';
  // Best effort: the lock is what excludes a second daemon, the record only names the holder.
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = ::pwrite(fd_, record.data(), record.size(), 0);
  }
}

}  // namespace fourpop::catalogue
