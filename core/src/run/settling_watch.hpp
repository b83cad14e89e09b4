#pragma once
// The run's settling checks (docs/model.md §8; analysis/settling.hpp): a check every
// check_interval_s of simulated time fed to the SettlingDetector, the progress text of the last
// verdict, and at the end how the run stopped (settled, or the cap with the reason it was not).
#include <string>

#include "fourpop/analysis/settling.hpp"
#include "fourpop/io/state_stream.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

class SettlingWatch {
 public:
  explicit SettlingWatch(const SettlingCriteria& criteria);

  // After every step: runs a check when `time` has reached the next one; true once a check has
  // found the run settled (the loop ends there).
  bool observe(const ParticleSet& particles, double time);

  // After the loop: how the run stopped, into `result` (settled, stop_reason, not_settled_reason,
  // description). When the cap came first, the final state is judged too, unless a check has
  // just done so.
  void finish(const ParticleSet& particles, double time, SettlingResult& result);

  // The settling part of the diagnostics: checks, their wall time, interval and window.
  void record(SimulationDiagnostics& d) const;

  // "contact", "settling 12/20 ms", ...: the state of the last check, for the progress reports.
  const std::string& text() const noexcept { return text_; }

  // For a checkpoint: the checks so far (restore_state gives them to a new detector in order, so
  // its verdict is judged again from the same history), the next check's time, the text, the
  // wall time spent and the settled state.
  void save_state(StateWriter& w) const;
  void restore_state(StateReader& r);

 private:
  const SettlingVerdict& check(const ParticleSet& particles, double time);

  SettlingDetector detector_;
  double check_interval_;
  double next_check_;
  std::string text_ = "contact";
  double wall_s_ = 0;  // spent in checks
  bool settled_ = false;
  double settled_time_s_ = 0;
};

}  // namespace fourpop
