#pragma once
// One daemon per catalogue (docs/service.md, "Catalogue"). A second fourpopd on the same file
// would requeue the jobs the first is running, with a false "previous daemon stopped" event, and
// run them twice. So the daemon holds an exclusive advisory lock (flock) on a file beside the
// catalogue, DB.lock, for its whole life, and a second one is refused naming the holder, which
// the lock file records (pid, listen address, start time).
//
// The kernel releases the lock when the holder's descriptor closes: at exit, and also after kill
// -9 or a crash, so a restart after either finds it free. The file itself stays; removing it
// would let a daemon lock a file that a later one has already replaced. The lock sits on its own
// file, not on the catalogue, because SQLite uses POSIX locks on the catalogue and on NFS flock
// is emulated with POSIX locks.
#include <string>

namespace fourpop::catalogue {

class CatalogueLock {
 public:
  // Locks the lock file of the catalogue at `catalogue_path` (symbolic links resolved, so two
  // spellings of one file share a lock) and records `holder` ("listening on ADDR") with this
  // process's pid and the time. Throws std::runtime_error naming the holder when another process
  // holds it, or naming the file and the system's reason when it cannot be opened.
  CatalogueLock(const std::string& catalogue_path, const std::string& holder);
  ~CatalogueLock();
  CatalogueLock(const CatalogueLock&) = delete;
  CatalogueLock& operator=(const CatalogueLock&) = delete;

  // Rewrites the holder's description (say, once the port bound to "...:0" is known).
  void describe_holder(const std::string& holder);
  const std::string& path() const { return path_; }

  // DB.lock for DB, with symbolic links in DB resolved.
  static std::string lock_path_for(const std::string& catalogue_path);

 private:
  std::string path_;
  std::string started_;
  int fd_ = -1;
};

}  // namespace fourpop::catalogue
