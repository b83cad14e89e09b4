#pragma once
// Settling detection (docs/model.md §8: an outcome is only an outcome once it has settled). Pure
// logic on a particle set and the history of earlier checks, so it can be tested on synthetic
// states; the run loop's settling owner (core/src/run/settling_watch.cpp) calls it every
// `check_interval_s` of simulated time. SettlingCriteria and NotSettledReason are records of the
// run, declared with the other run records in fourpop/run_result.hpp.
//
// A check labels the fragments (the analysis's friends-of-friends), sorts them into the four
// populations, and measures for every fragment above the resolution limit that holds material of
// both bodies the body-wise velocity across the contact (projectile part minus target part, along
// the line between their centres of mass), and for every pair of separate large fragments whether
// they are closing on each other on a course that meets. A run is settled when, over the last
// `window_s`, every check was calm (no body-wise speed across a contact and no closing speed above
// `speed_tolerance_mps`) and the populations stayed within tolerance of the latest check.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fourpop/material/material_parameters.hpp"
#include "fourpop/run_result.hpp"
#include "fourpop/scenario/collision_spec.hpp"
#include "fourpop/sph/particles.hpp"

namespace fourpop {

// docs/model.md §3 moduli: c_l = sqrt((K + 4μ/3)/ρ) of a body at rest at its initial filling
// factor.
double longitudinal_sound_speed_mps(double filling_factor, const MaterialParameters& m);

// Longitudinal sound crossing time of the larger body's diameter, s (the largest fragment is at
// most the merged bodies, and they settle on this time scale).
double sound_crossing_time_s(const CollisionSpec& spec, const MaterialParameters& m);

// The cap when the spec leaves end_time_s unset: 4 (r_t + r_p)/v0 (the bodies' traverse of each
// other at the impact speed, twice over) plus 20 sound crossing times, clamped to [1e-4, 100] s.
double default_end_time_cap_s(const CollisionSpec& spec, const MaterialParameters& m);

// spec.end_time_s when set, else default_end_time_cap_s (the second form resolves the spec's
// material preset and overrides itself; it throws SpecError for an unknown preset).
double end_time_cap_s(const CollisionSpec& spec, const MaterialParameters& m);
double end_time_cap_s(const CollisionSpec& spec);

// The criteria of a run, from the spec's numerics (settling_*), its geometry and material.
SettlingCriteria settling_criteria(const CollisionSpec& spec, const MaterialParameters& m,
                                   std::uint64_t smaller_body_particles, double linking_length_m);

// What one check measured.
struct SettlingCheck {
  double time_s = 0;
  std::array<double, 4> population_mass_kg{};  // largest, second, power law, sub-resolution
  std::array<std::uint64_t, 4> population_fragments{};
  std::uint32_t fragments = 0;        // every fragment, single particles included
  std::uint32_t large_fragments = 0;  // fragments of >= resolution_particles
  // Largest body-wise speed across a contact inside one fragment: > 0 receding, < 0 approaching
  // (the two are tracked separately), m/s. 0 when no fragment holds enough of both bodies.
  double max_receding_mps = 0;
  double max_approaching_mps = 0;
  // Largest closing speed of two separate large fragments whose straight paths meet, m/s.
  double max_closing_mps = 0;
};

SettlingCheck settling_check(const ParticleSet& particles, double time_s,
                             const SettlingCriteria& criteria);

enum class SettlingState : std::uint8_t {
  contact,      // bodies linked and still approaching each other (compaction goes on)
  separating,   // bodies still linked but moving apart (a slow rebound)
  approaching,  // separate large fragments on course to meet
  changing,     // calm, but the populations changed since the last check
  settling,     // calm and unchanged, window not yet complete
  settled,
};

const char* settling_state_name(SettlingState s);         // "contact", ...
const char* not_settled_reason_name(NotSettledReason r);  // "IN_CONTACT_RECEDING", ... (proto)

struct SettlingVerdict {
  SettlingState state = SettlingState::contact;
  NotSettledReason reason = NotSettledReason::in_contact_compacting;
  double calm_since_s = -1;  // start of the current calm, unchanged stretch; < 0 when none
  double time_s = 0;         // the check this verdict is of
  bool settled() const { return state == SettlingState::settled; }
};

// Progress text: "contact", "separating", "approaching", "changing", "settling 12/20 ms",
// "settled".
std::string settling_progress_text(const SettlingVerdict& verdict,
                                   const SettlingCriteria& criteria);

// A reason in words, with the numbers of the check that decided it.
std::string not_settled_description(const SettlingVerdict& verdict, const SettlingCheck& check,
                                    const SettlingCriteria& criteria);

class SettlingDetector {
 public:
  explicit SettlingDetector(SettlingCriteria criteria);
  // Appends a check (times must increase) and judges the history.
  const SettlingVerdict& add(const SettlingCheck& check);
  const SettlingVerdict& verdict() const { return verdict_; }
  const std::vector<SettlingCheck>& history() const { return history_; }
  const SettlingCriteria& criteria() const { return criteria_; }

 private:
  bool calm(const SettlingCheck& c) const;
  bool same_partition(const SettlingCheck& a, const SettlingCheck& b) const;

  SettlingCriteria criteria_;
  std::vector<SettlingCheck> history_;
  SettlingVerdict verdict_;
};

}  // namespace fourpop
