#include "settling_watch.hpp"

#include <chrono>
#include <sstream>

namespace fourpop {

SettlingWatch::SettlingWatch(const SettlingCriteria& criteria)
    : detector_(criteria),
      check_interval_(criteria.check_interval_s),
      next_check_(criteria.check_interval_s) {}

const SettlingVerdict& SettlingWatch::check(const ParticleSet& particles, double time) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const SettlingVerdict& verdict =
      detector_.add(settling_check(particles, time, detector_.criteria()));
  wall_s_ += std::chrono::duration<double>(Clock::now() - start).count();
  return verdict;
}

bool SettlingWatch::observe(const ParticleSet& particles, double time) {
  if (!(time >= next_check_ * (1 - 1e-12))) return false;
  const SettlingVerdict& verdict = check(particles, time);
  while (next_check_ <= time * (1 + 1e-12)) next_check_ += check_interval_;
  text_ = settling_progress_text(verdict, detector_.criteria());
  if (verdict.settled()) {
    settled_ = true;
    settled_time_s_ = verdict.time_s;
  }
  return settled_;
}

void SettlingWatch::finish(const ParticleSet& particles, double time, SettlingResult& result) {
  const SettlingCriteria& criteria = detector_.criteria();
  result.settled = settled_;
  result.settled_time_s = settled_time_s_;
  result.stop_reason = settled_ ? StopReason::settled : StopReason::cap_reached;
  if (!settled_) {
    if (detector_.history().empty() || detector_.history().back().time_s < time)
      check(particles, time);
    const SettlingVerdict& verdict = detector_.verdict();
    // A final check may find the window complete exactly at the cap: that is settled too.
    if (verdict.settled()) {
      settled_ = true;
      settled_time_s_ = verdict.time_s;
      result.settled = true;
      result.settled_time_s = verdict.time_s;
      result.stop_reason = StopReason::settled;
    } else {
      result.not_settled_reason = verdict.reason;
      result.description = not_settled_description(verdict, detector_.history().back(), criteria);
    }
    text_ = settling_progress_text(verdict, criteria);
  }
  if (result.settled) {
    std::ostringstream text;
    text << "settled at " << result.settled_time_s * 1e3 << " ms: calm and unchanged over the "
         << criteria.window_s * 1e3 << " ms window";
    result.description = text.str();
  }
}

void SettlingWatch::record(SimulationDiagnostics& d) const {
  d.settling_checks = detector_.history().size();
  d.settling_time_s = wall_s_;
  d.settling_check_interval_s = check_interval_;
  d.settling_window_s = detector_.criteria().window_s;
}

void SettlingWatch::save_state(StateWriter& w) const {
  w.tag("STLW");
  w.f64(next_check_);
  w.text(text_);
  w.f64(wall_s_);
  w.flag(settled_);
  w.f64(settled_time_s_);
  w.u64(detector_.history().size());
  for (const SettlingCheck& c : detector_.history()) {
    w.f64(c.time_s);
    for (double m : c.population_mass_kg) w.f64(m);
    for (std::uint64_t f : c.population_fragments) w.u64(f);
    w.u32(c.fragments);
    w.u32(c.large_fragments);
    w.f64(c.max_receding_mps);
    w.f64(c.max_approaching_mps);
    w.f64(c.max_closing_mps);
  }
}

void SettlingWatch::restore_state(StateReader& r) {
  r.expect_tag("STLW");
  next_check_ = r.f64();
  text_ = r.text();
  wall_s_ = r.f64();
  settled_ = r.flag();
  settled_time_s_ = r.f64();
  const std::uint64_t checks = r.u64();
  constexpr std::size_t kCheckBytes = 8 + 4 * 8 + 4 * 8 + 4 + 4 + 3 * 8;
  if (checks > r.remaining() / kCheckBytes)
    throw CheckpointError("the settling checks are cut short");
  detector_ = SettlingDetector(detector_.criteria());
  for (std::uint64_t k = 0; k < checks; ++k) {
    SettlingCheck c;
    c.time_s = r.f64();
    for (double& m : c.population_mass_kg) m = r.f64();
    for (std::uint64_t& f : c.population_fragments) f = r.u64();
    c.fragments = r.u32();
    c.large_fragments = r.u32();
    c.max_receding_mps = r.f64();
    c.max_approaching_mps = r.f64();
    c.max_closing_mps = r.f64();
    if (!detector_.history().empty() && !(c.time_s > detector_.history().back().time_s))
      throw CheckpointError("the settling checks are not in time order");
    detector_.add(c);
  }
}

}  // namespace fourpop
