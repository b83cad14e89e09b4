#include "fourpop/collision.hpp"

#include <chrono>
#include <ctime>
#include <sstream>
#include <utility>

#include "fourpop/analysis/collision_analysis.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/version.hpp"

namespace fourpop {
namespace {

// RFC 3339 in UTC, to the second: "2026-12-13T19:40:00Z".
std::string utc_now_rfc3339() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace

Outcome run_collision(const CollisionSpec& spec, const ProgressCallback& progress,
                      std::stop_token stop) {
  // simulate() validates the spec before it allocates anything (throws SpecError).
  const SimulationResult result = simulate(spec, progress, stop);

  AnalysisOptions options;
  options.linking_length_m = linking_length(
      result.particles.size() > 0 ? result.particles : result.initial, spec.numerics);
  Outcome outcome = analyse_collision(result, options);  // checks the invariants
  outcome.spec = spec;

  Provenance& provenance = outcome.provenance;
  provenance.code_version = code_version();
  provenance.material_preset = spec.material.preset;
  provenance.material = material_to_map(result.material);
  provenance.numerics = spec.numerics;
  provenance.choices = numerics_choices(spec.numerics);
  provenance.choices.merge(
      analysis_choices(options));  // disjoint names: "analysis.*", "classification.*"
  const SettlingCriteria& c = result.settling.criteria;
  std::ostringstream resolved;
  resolved.precision(6);
  resolved << "check interval " << c.check_interval_s << " s, window " << c.window_s
           << " s, minimum time " << c.minimum_time_s << " s, speed tolerance "
           << c.speed_tolerance_mps << " m/s, mass tolerance " << c.mass_tolerance
           << ", resolution " << c.resolution_particles << " particles, linking length "
           << c.linking_length_m << " m; cap " << result.settling.end_time_cap_s << " s ("
           << (result.settling.automatic_cap ? "automatic" : "spec end_time_s") << ")";
  provenance.choices["settling.resolved"] = resolved.str();
  provenance.created_at = utc_now_rfc3339();
  return outcome;
}

}  // namespace fourpop
