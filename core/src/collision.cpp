#include "fourpop/collision.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "fourpop/analysis/collision_analysis.hpp"
#include "fourpop/material/material_parameters.hpp"
#include "fourpop/material/porosity_stress_update.hpp"
#include "fourpop/numerics_choices.hpp"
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
                      std::stop_token stop, const CheckpointOptions& checkpoints) {
  // simulate() validates the spec before it allocates anything (throws SpecError).
  const SimulationResult result = simulate(spec, progress, stop, checkpoints);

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
  if (spec.numerics.tensile_failure != TensileFailureCriterion::none) {
    std::ostringstream failure;
    failure.precision(6);
    failure << "ε_f = "
            << resolved_tensile_failure_strain(
                   spec.numerics, spec.numerics.smoothing_length_factor * spec.lattice_spacing_m);
    provenance.choices["tensile_failure.resolved"] = failure.str();
  }
  provenance.created_at = utc_now_rfc3339();
  return outcome;
}

Outcome analyse_snapshot(const Snapshot& initial, const Snapshot& state, const Numerics& numerics) {
  SimulationResult result;
  result.initial = initial.particles;
  result.particles = state.particles;
  result.material = material_preset(kDefaultMaterialPreset);
  result.material.matrix_density_kgpm3 = state.matrix_density_kgpm3;
  const ParticleSet& start = initial.particles;
  // One pass over the initial state: the bodies (masses, counts) for the analysis, and for the
  // spec as far as the initial state tells it each body's centre of mass, velocity and mean φ.
  std::array<double, 2> mass{}, phi{}, radius{};
  std::array<std::uint64_t, 2> count{};
  std::array<Vec3, 2> centre{}, velocity{};
  std::uint32_t largest_id = 0;
  const auto body_of = [&](std::size_t i) {
    return start.body[i] == std::uint8_t(BodyId::target) ? 0u : 1u;
  };
  for (std::size_t i = 0; i < start.size(); ++i) {
    largest_id = std::max(largest_id, start.id[i]);
    const unsigned b = body_of(i);
    const double m = start.mass[i];
    mass[b] += m;
    ++count[b];
    phi[b] += m * start.density[i] / state.matrix_density_kgpm3;
    const double x[3] = {start.x[i], start.y[i], start.z[i]};
    const double v[3] = {start.vx[i], start.vy[i], start.vz[i]};
    for (int k = 0; k < 3; ++k) centre[b][k] += m * x[k], velocity[b][k] += m * v[k];
  }
  result.bodies = {mass[0], mass[1], count[0], count[1]};
  std::vector<char> present(std::size_t(largest_id) + 1, 0);
  for (const std::uint32_t id : state.particles.id) {
    if (id > largest_id)
      throw std::invalid_argument("the snapshot holds particles the initial one does not");
    present[id] = 1;
  }
  for (std::size_t i = 0; i < start.size(); ++i)
    if (!present[start.id[i]]) result.removed.push_back_from(start, i);

  AnalysisOptions options;
  options.linking_length_m =
      linking_length(state.particles.size() > 0 ? state.particles : start, numerics);
  Outcome outcome = analyse_collision(result, options);

  // Radius = farthest particle from the body's centre + Δx/2, Δx from a particle's volume.
  for (unsigned b = 0; b < 2; ++b)
    for (int k = 0; k < 3; ++k) centre[b][k] /= mass[b], velocity[b][k] /= mass[b];
  const double spacing = start.size() ? std::cbrt(start.mass[0] / start.density[0]) : 0;
  for (std::size_t i = 0; i < start.size(); ++i) {
    const unsigned b = body_of(i);
    const double r =
        std::hypot(start.x[i] - centre[b][0], start.y[i] - centre[b][1], start.z[i] - centre[b][2]);
    radius[b] = std::max(radius[b], r + 0.5 * spacing);
  }
  CollisionSpec& spec = outcome.spec;
  spec.target = {radius[0], phi[0] / mass[0], {0, 0, 0}};
  spec.projectile = {radius[1], phi[1] / mass[1], {0, 0, 0}};
  spec.velocity_mps = std::hypot(velocity[1][0] - velocity[0][0], velocity[1][1] - velocity[0][1],
                                 velocity[1][2] - velocity[0][2]);
  spec.lattice_spacing_m = spacing;
  spec.end_time_s = state.time_s;
  spec.numerics = numerics;
  outcome.provenance.code_version = code_version();
  outcome.provenance.numerics = numerics;
  outcome.provenance.choices = analysis_choices(options);
  outcome.provenance.created_at = utc_now_rfc3339();
  return outcome;
}

}  // namespace fourpop
