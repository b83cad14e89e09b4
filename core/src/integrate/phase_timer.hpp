#pragma once
// The stepper's phase timing (PhaseTimes, integrate/kick_drift_kick.hpp): a PhaseTimer adds the
// wall time from its construction to stop() (or to the end of its scope) to one phase's total.
// Two clock reads a phase, never inside a particle loop.
#include <chrono>

namespace fourpop {

class PhaseTimer {
 public:
  using Clock = std::chrono::steady_clock;

  explicit PhaseTimer(double& total_s) noexcept : total_s_(&total_s), start_(Clock::now()) {}
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;
  ~PhaseTimer() { stop(); }

  // Adds the time since the construction to the total, once.
  void stop() noexcept {
    if (!total_s_) return;
    *total_s_ += std::chrono::duration<double>(Clock::now() - start_).count();
    total_s_ = nullptr;
  }

 private:
  double* total_s_;
  Clock::time_point start_;
};

}  // namespace fourpop
