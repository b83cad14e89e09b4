#pragma once
// Errors raised by the core. The daemon maps them to gRPC codes at its edge (docs/design.md §7):
// SpecError -> INVALID_ARGUMENT, SimulationError -> the job FAILS with its message,
// Cancelled -> the job is CANCELLED.
#include <stdexcept>
#include <string>

namespace fourpop {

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

// A broken invariant of the analysis (mass not conserved, populations out of order): a bug.
class InvariantViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

}  // namespace fourpop
