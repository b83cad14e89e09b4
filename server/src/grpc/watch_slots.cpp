#include "grpc/watch_slots.hpp"

namespace fourpop::server {

std::string peer_address(std::string_view peer) {
  if (peer.rfind("ipv4:", 0) != 0 && peer.rfind("ipv6:", 0) != 0) return std::string(peer);
  const auto colon = peer.rfind(':');
  return std::string(colon > 4 ? peer.substr(0, colon) : peer);
}

WatchSlots::Slot::~Slot() {
  if (slots_) slots_->release(address_);
}

std::optional<WatchSlots::Slot> WatchSlots::acquire(std::string_view peer, std::string& refusal) {
  std::string address = peer_address(peer);
  const std::lock_guard lock(mutex_);
  if (open_ >= limits_.per_daemon) {
    refusal = "this daemon already has " + std::to_string(open_) +
              " open watches, its limit (--max-watches); wait for one to end, or poll with "
              "`fourpop status`";
    return std::nullopt;
  }
  const auto found = open_by_address_.find(address);
  const std::size_t from_address = found == open_by_address_.end() ? 0 : found->second;
  if (from_address >= limits_.per_peer) {
    refusal = "this client address already has " + std::to_string(from_address) +
              " open watches, the limit per address (--max-watches-per-peer); wait for one to "
              "end, or poll with `fourpop status`";
    return std::nullopt;
  }
  ++open_by_address_[address];
  ++open_;
  return Slot(this, std::move(address));
}

void WatchSlots::release(const std::string& address) {
  const std::lock_guard lock(mutex_);
  --open_;
  const auto found = open_by_address_.find(address);
  if (found != open_by_address_.end() && --found->second == 0) open_by_address_.erase(found);
}

std::size_t WatchSlots::open() const {
  const std::lock_guard lock(mutex_);
  return open_;
}

Job WatchJobReads::get(const std::string& job_id, std::uint64_t change,
                       const std::function<Job()>& read) {
  {
    const std::lock_guard lock(mutex_);
    const auto found = entries_.find(job_id);
    if (found != entries_.end() && found->second.change >= change) return found->second.job;
  }
  // Read outside the lock: watchers of other jobs do not wait for this one.
  Job job = read();
  const std::lock_guard lock(mutex_);
  if (entries_.size() >= kMaxEntries) entries_.clear();
  auto& entry = entries_[job_id];
  if (entry.change <= change) entry = Entry{change, job};
  return job;
}

}  // namespace fourpop::server
