#include "checkpoint_schedule.hpp"

#include <utility>

#include "fourpop/number_text.hpp"

namespace fourpop {
namespace {

std::string at_step(std::uint64_t step, double time_s) {
  return "step " + std::to_string(step) + ", t = " + number_text(time_s, 6) + " s";
}

}  // namespace

CheckpointSchedule::CheckpointSchedule(const CheckpointOptions& options, const CollisionSpec& spec)
    : options_(options), identity_(enabled() ? checkpoint_spec_identity(spec) : std::string()) {}

std::optional<Checkpoint> CheckpointSchedule::load() const {
  if (!enabled()) return std::nullopt;
  if (!checkpoint_exists(options_.path)) {
    report(CheckpointEvent::Kind::started,
           "no checkpoint at " + options_.path + " yet: starting from step 0");
    return std::nullopt;
  }
  try {
    return read_checkpoint(options_.path, identity_);
  } catch (const CheckpointError& e) {
    report(CheckpointEvent::Kind::refused, std::string(e.what()) + "; starting from step 0");
    return std::nullopt;
  }
}

void CheckpointSchedule::resumed(const CheckpointInfo& info) const {
  report(CheckpointEvent::Kind::resumed,
         "resumed from checkpoint " + options_.path + " at " + at_step(info.step, info.time_s),
         info.step, info.time_s, info.bytes);
}

void CheckpointSchedule::refused(const std::string& why) const {
  report(CheckpointEvent::Kind::refused,
         "checkpoint " + options_.path + " refused: " + why + "; starting from step 0");
}

bool CheckpointSchedule::due(Clock::time_point now, std::uint64_t steps) const {
  if (!enabled()) return false;
  if (stopping(steps)) return true;
  return options_.interval_s > 0 &&
         std::chrono::duration<double>(now - last_).count() >= options_.interval_s;
}

bool CheckpointSchedule::stopping(std::uint64_t steps) const {
  return (options_.stop_requested && options_.stop_requested->load()) ||
         (options_.stop_at_step > 0 && steps >= options_.stop_at_step);
}

bool CheckpointSchedule::write(std::uint64_t particles, std::uint64_t step, double time_s,
                               std::string_view payload, Clock::time_point now) {
  last_ = now;  // a failed write is not retried at every step
  CheckpointInfo info;
  info.spec_identity = identity_;
  info.particles = particles;
  info.step = step;
  info.time_s = time_s;
  try {
    const std::uint64_t bytes = write_checkpoint(options_.path, info, payload);
    report(CheckpointEvent::Kind::written,
           "checkpoint written to " + options_.path + " at " + at_step(step, time_s) + " (" +
               std::to_string(bytes) + " bytes)",
           step, time_s, bytes);
    return true;
  } catch (const CheckpointError& e) {
    report(CheckpointEvent::Kind::write_failed, e.what(), step, time_s);
    return false;
  }
}

void CheckpointSchedule::report(CheckpointEvent::Kind kind, std::string message, std::uint64_t step,
                                double time_s, std::uint64_t bytes) const {
  if (!options_.on_event) return;
  CheckpointEvent event;
  event.kind = kind;
  event.message = std::move(message);
  event.step = step;
  event.time_s = time_s;
  event.bytes = bytes;
  options_.on_event(event);
}

}  // namespace fourpop
