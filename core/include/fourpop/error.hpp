#pragma once
// Errors raised by the core. The daemon maps them to gRPC codes at its edge (docs/design.md §7):
// SpecError -> INVALID_ARGUMENT, SimulationError -> the job FAILS with its message,
// Cancelled -> the job is CANCELLED.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace fourpop {

// Text from a spec file or a command line made safe to quote in a message: a control byte (NUL
// included, which cut the message where what() is read as a C string), DEL, and a byte that is
// not part of well-formed UTF-8 (random bytes) each become "\xNN"; the rest is kept as it is.
std::string printable(std::string_view text);

// An input value outside its declared range. `field` is the spec path ("target.radius_m").
class SpecError : public std::invalid_argument {
 public:
  SpecError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const noexcept { return field_; }

 private:
  std::string field_;
};

// A run that cannot go on (time step collapse, non-finite state). It never produces an outcome.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The run's stop token was triggered.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

// The run was asked to stop with a checkpoint (CheckpointOptions, fourpop/simulation.hpp), wrote
// it and stopped: no outcome, but the same call resumes it from `path`.
class Checkpointed : public std::runtime_error {
 public:
  Checkpointed(std::string path, std::uint64_t step, double time_s, const std::string& message)
      : std::runtime_error(message), path_(std::move(path)), step_(step), time_s_(time_s) {}
  const std::string& path() const noexcept { return path_; }
  std::uint64_t step() const noexcept { return step_; }
  double time_s() const noexcept { return time_s_; }

 private:
  std::string path_;
  std::uint64_t step_;
  double time_s_;
};

// A broken invariant of the analysis (mass not conserved, populations out of order): a bug.
class InvariantViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace fourpop
