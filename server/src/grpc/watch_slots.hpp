#pragma once
// The cap on open WatchJob streams (docs/service.md, "Watching a job"). The synchronous server
// gives each open stream a thread for its whole life, and each one reads the job back whenever
// anything changes, so without a cap a few thousand watches starved every other call. A watch
// takes a slot for its life; beyond `per_daemon` open watches in all, or `per_peer` from one
// client address (the peer without its port), it is refused with RESOURCE_EXHAUSTED.
//
// WatchJobReads makes the watches of one job share its catalogue reads: a change wakes every
// watcher, and each used to read its job back through the reader pool (2,000 watchers were 2,000
// reads per progress update, connections opened and closed beyond the pool's 32, the writer
// starved into "database is locked"); now each job is read once per change.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "job/job.hpp"

namespace fourpop::server {

struct WatchLimits {
  std::size_t per_daemon = 256;  // --max-watches
  std::size_t per_peer = 64;     // --max-watches-per-peer
};

// "ipv4:10.0.0.1:5555" -> "ipv4:10.0.0.1", "ipv6:[::1]:5555" -> "ipv6:[::1]"; anything else
// (a Unix socket) as it is.
std::string peer_address(std::string_view peer);

class WatchSlots {
 public:
  explicit WatchSlots(WatchLimits limits) : limits_(limits) {}
  WatchSlots(const WatchSlots&) = delete;
  WatchSlots& operator=(const WatchSlots&) = delete;

  // Held by one open watch; gives its slot back when destroyed.
  class Slot {
   public:
    Slot(Slot&& other) noexcept : slots_(other.slots_), address_(std::move(other.address_)) {
      other.slots_ = nullptr;
    }
    Slot& operator=(Slot&&) = delete;
    ~Slot();

   private:
    friend class WatchSlots;
    Slot(WatchSlots* slots, std::string address) : slots_(slots), address_(std::move(address)) {}
    WatchSlots* slots_;
    std::string address_;
  };

  // A slot for a watch from `peer`, or nullopt with `refusal` saying which limit is reached.
  std::optional<Slot> acquire(std::string_view peer, std::string& refusal);

  std::size_t open() const;  // watches holding a slot now

 private:
  void release(const std::string& address);

  const WatchLimits limits_;
  mutable std::mutex mutex_;
  std::size_t open_ = 0;
  std::map<std::string, std::size_t> open_by_address_;
};

class WatchJobReads {
 public:
  // The job as read at or after change `change` (JobService::change_count, taken before this
  // call): from an earlier read of the same job at that change, or `read()` now.
  Job get(const std::string& job_id, std::uint64_t change, const std::function<Job()>& read);

 private:
  struct Entry {
    std::uint64_t change;
    Job job;
  };
  static constexpr std::size_t kMaxEntries = 1024;  // jobs remembered; more clears them all
  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace fourpop::server
