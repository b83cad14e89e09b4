#pragma once
// Following a job's WatchJob stream until it finishes: shared by `watch` and `submit --wait`.
#include <ostream>
#include <string>

#include "connection.hpp"
#include "context.hpp"

namespace fourpop::client {

struct WatchDisplay {
  std::ostream& stream;     // where progress goes
  bool live = false;        // a terminal: one redrawn bar; otherwise plain lines
  bool json_lines = false;  // every update as one line of Job JSON (watch --format json/jsonl)
};

// Streams the job without a deadline (it lasts as long as the job) and returns its final state.
// Ctrl-C stops watching only (the job keeps running) and throws CommandError(cancelled); a lost
// server throws CommandError(unavailable) naming the address.
v1::Job follow_job(Connection& connection, const Context& context, const std::string& job_id,
                   const WatchDisplay& display);

// 0 for SUCCEEDED; FAILED and CANCELLED become CommandError(failure / cancelled) with the reason.
void require_success(const v1::Job& job);

}  // namespace fourpop::client
