#include "fourpop/analysis/settling.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "fourpop/analysis/friends_of_friends.hpp"
#include "fourpop/material/registered_material_model.hpp"

namespace fourpop {
namespace {

// Pairs of separate fragments are tested among this many of the heaviest large fragments only:
// the closing test is O(K²), and fragments lighter than the 64th are power-law debris whose
// re-collisions change the populations below the mass tolerance.
constexpr std::size_t kMaxClosingFragments = 64;

struct Moments {
  double mass = 0;
  std::uint64_t particles = 0;
  double mx = 0, my = 0, mz = 0, px = 0, py = 0, pz = 0;
  void add(const ParticleSet& s, std::size_t i) {
    const double m = s.mass[i];
    mass += m;
    ++particles;
    mx += m * s.x[i];
    my += m * s.y[i];
    mz += m * s.z[i];
    px += m * s.vx[i];
    py += m * s.vy[i];
    pz += m * s.vz[i];
  }
  Vec3 centre() const { return {mx / mass, my / mass, mz / mass}; }
  Vec3 velocity() const { return {px / mass, py / mass, pz / mass}; }
};

struct Fragment {
  Moments all, body[2];  // body[0] target, body[1] projectile
  double bounding_radius_m = 0;
};

double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3 minus(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

std::string ms(double s) {
  std::ostringstream out;
  out.precision(3);
  out << s * 1e3;
  return out.str();
}

}  // namespace

double longitudinal_sound_speed_mps(double filling_factor, const MaterialParameters& m) {
  const ElasticModuli moduli = RunMaterialModel::moduli(filling_factor, m);
  const double k = moduli.bulk_pa, mu = moduli.shear_pa;
  return std::sqrt((k + 4.0 * mu / 3.0) / (filling_factor * m.matrix_density_kgpm3));
}

double sound_crossing_time_s(const CollisionSpec& spec, const MaterialParameters& m) {
  const BodySpec& larger =
      spec.target.radius_m >= spec.projectile.radius_m ? spec.target : spec.projectile;
  return 2.0 * larger.radius_m / longitudinal_sound_speed_mps(larger.filling_factor, m);
}

double default_end_time_cap_s(const CollisionSpec& spec, const MaterialParameters& m) {
  const double traverse =
      4.0 * (spec.target.radius_m + spec.projectile.radius_m) / std::max(spec.velocity_mps, 1e-12);
  return std::clamp(traverse + 20.0 * sound_crossing_time_s(spec, m), 1e-4, 100.0);
}

double end_time_cap_s(const CollisionSpec& spec, const MaterialParameters& m) {
  return spec.end_time_s ? *spec.end_time_s : default_end_time_cap_s(spec, m);
}

double end_time_cap_s(const CollisionSpec& spec) {
  if (spec.end_time_s) return *spec.end_time_s;
  MaterialParameters material = material_preset(spec.material.preset);
  apply_material_overrides(material, spec.material.overrides);
  return default_end_time_cap_s(spec, material);
}

SettlingCriteria settling_criteria(const CollisionSpec& spec, const MaterialParameters& m,
                                   std::uint64_t smaller_body_particles, double linking_length_m) {
  const Numerics& n = spec.numerics;
  SettlingCriteria c;
  c.window_s = n.settling_window_crossings * sound_crossing_time_s(spec, m);
  c.check_interval_s = c.window_s / double(n.settling_checks_per_window);
  c.minimum_time_s =
      std::max(c.window_s, n.settling_minimum_crossings * sound_crossing_time_s(spec, m));
  c.mass_tolerance = n.settling_mass_tolerance;
  c.speed_tolerance_mps = n.settling_speed_tolerance * spec.velocity_mps;
  // A body part or fragment needs 1 % of the smaller body (and at least 4 particles) before its
  // centre-of-mass velocity is a body's velocity rather than one particle's oscillation.
  c.resolution_particles = std::max<std::uint64_t>(4, (smaller_body_particles + 99) / 100);
  c.linking_length_m = linking_length_m;
  return c;
}

SettlingCheck settling_check(const ParticleSet& ps, double time_s,
                             const SettlingCriteria& criteria) {
  SettlingCheck check;
  check.time_s = time_s;
  if (ps.size() == 0) return check;
  const FragmentLabels labels = find_fragments(ps, criteria.linking_length_m);
  const bool have_bodies = ps.body.size() == ps.size();
  std::vector<Fragment> fragments(labels.count);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    Fragment& f = fragments[labels.fragment[i]];
    f.all.add(ps, i);
    const int b = have_bodies && ps.body[i] == std::uint8_t(BodyId::projectile) ? 1 : 0;
    f.body[b].add(ps, i);
  }
  std::vector<Vec3> centre(labels.count);
  for (std::uint32_t f = 0; f < labels.count; ++f) centre[f] = fragments[f].all.centre();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const std::uint32_t f = labels.fragment[i];
    const Vec3 r = minus({ps.x[i], ps.y[i], ps.z[i]}, centre[f]);
    fragments[f].bounding_radius_m = std::max(fragments[f].bounding_radius_m, std::sqrt(dot(r, r)));
  }

  // Populations as the analysis sorts them (four_populations.cpp): heaviest first.
  std::vector<std::uint32_t> order(labels.count);
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    if (fragments[a].all.mass != fragments[b].all.mass)
      return fragments[a].all.mass > fragments[b].all.mass;
    if (fragments[a].all.particles != fragments[b].all.particles)
      return fragments[a].all.particles > fragments[b].all.particles;
    return a < b;
  });
  check.fragments = labels.count;
  std::vector<std::uint32_t> large;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Fragment& f = fragments[order[k]];
    const int population = k == 0 ? 0 : f.all.particles < 2 ? 3 : k == 1 ? 1 : 2;
    check.population_mass_kg[std::size_t(population)] += f.all.mass;
    ++check.population_fragments[std::size_t(population)];
    if (f.all.particles < criteria.resolution_particles) continue;
    large.push_back(order[k]);
    // Body-wise velocity across the contact: projectile part relative to target part, along the
    // line between their centres.
    if (f.body[0].particles < criteria.resolution_particles ||
        f.body[1].particles < criteria.resolution_particles)
      continue;
    const Vec3 d = minus(f.body[1].centre(), f.body[0].centre());
    const double distance = std::sqrt(dot(d, d));
    if (!(distance > 0)) continue;
    const double u = dot(minus(f.body[1].velocity(), f.body[0].velocity()), d) / distance;
    check.max_receding_mps = std::max(check.max_receding_mps, u);
    check.max_approaching_mps = std::max(check.max_approaching_mps, -u);
  }
  check.large_fragments = std::uint32_t(large.size());

  // Separate large fragments closing on each other on straight paths that come within their
  // bounding radii plus a linking length: they will touch again.
  const std::size_t k_max = std::min(large.size(), kMaxClosingFragments);
  for (std::size_t a = 0; a < k_max; ++a) {
    for (std::size_t b = a + 1; b < k_max; ++b) {
      const Fragment& fa = fragments[large[a]];
      const Fragment& fb = fragments[large[b]];
      const Vec3 r = minus(centre[large[b]], centre[large[a]]);
      const Vec3 v = minus(fb.all.velocity(), fa.all.velocity());
      const double rv = dot(r, v), vv = dot(v, v), rr = dot(r, r);
      if (!(rv < 0) || !(vv > 0) || !(rr > 0)) continue;
      const double tau = -rv / vv;  // time of closest approach
      const Vec3 closest{r[0] + tau * v[0], r[1] + tau * v[1], r[2] + tau * v[2]};
      const double reach = fa.bounding_radius_m + fb.bounding_radius_m + criteria.linking_length_m;
      if (dot(closest, closest) > reach * reach) continue;
      check.max_closing_mps = std::max(check.max_closing_mps, -rv / std::sqrt(rr));
    }
  }
  return check;
}

const char* settling_state_name(SettlingState s) {
  switch (s) {
    case SettlingState::contact:
      return "contact";
    case SettlingState::separating:
      return "separating";
    case SettlingState::approaching:
      return "approaching";
    case SettlingState::changing:
      return "changing";
    case SettlingState::settling:
      return "settling";
    case SettlingState::settled:
      return "settled";
  }
  return "unknown";
}

const char* not_settled_reason_name(NotSettledReason r) {
  switch (r) {
    case NotSettledReason::none:
      return "NOT_SETTLED_REASON_UNSPECIFIED";
    case NotSettledReason::in_contact_receding:
      return "IN_CONTACT_RECEDING";
    case NotSettledReason::in_contact_compacting:
      return "IN_CONTACT_COMPACTING";
    case NotSettledReason::fragments_approaching:
      return "FRAGMENTS_APPROACHING";
    case NotSettledReason::partition_changing:
      return "PARTITION_CHANGING";
    case NotSettledReason::window_incomplete:
      return "WINDOW_INCOMPLETE";
  }
  return "NOT_SETTLED_REASON_UNSPECIFIED";
}

std::string settling_progress_text(const SettlingVerdict& v, const SettlingCriteria& c) {
  if (v.state == SettlingState::settling) {
    return "settling " + ms(std::max(0.0, v.time_s - v.calm_since_s)) + "/" + ms(c.window_s) +
           " ms";
  }
  return settling_state_name(v.state);
}

std::string not_settled_description(const SettlingVerdict& v, const SettlingCheck& c,
                                    const SettlingCriteria& k) {
  std::ostringstream out;
  out.precision(3);
  out << "not settled at " << ms(v.time_s) << " ms: ";
  switch (v.reason) {
    case NotSettledReason::in_contact_receding:
      out << "still in contact but receding (body-wise " << c.max_receding_mps << " m/s > "
          << k.speed_tolerance_mps << " m/s)";
      break;
    case NotSettledReason::in_contact_compacting:
      out << "still in contact and approaching (body-wise " << c.max_approaching_mps << " m/s > "
          << k.speed_tolerance_mps << " m/s)";
      break;
    case NotSettledReason::fragments_approaching:
      out << "separate fragments still closing on each other (" << c.max_closing_mps << " m/s > "
          << k.speed_tolerance_mps << " m/s)";
      break;
    case NotSettledReason::partition_changing:
      out << "partition still changing (" << c.fragments << " fragments, populations moved by "
          << "more than " << k.mass_tolerance << " of the mass within the last check)";
      break;
    case NotSettledReason::window_incomplete:
      out << "calm and unchanged for " << ms(std::max(0.0, v.time_s - v.calm_since_s)) << " of the "
          << ms(k.window_s) << " ms window";
      break;
    case NotSettledReason::none:
      out << "settled";
      break;
  }
  return out.str();
}

SettlingDetector::SettlingDetector(SettlingCriteria criteria) : criteria_(criteria) {
  if (!(criteria_.window_s >= 0) || !(criteria_.speed_tolerance_mps >= 0) ||
      !(criteria_.mass_tolerance >= 0))
    throw std::invalid_argument("SettlingDetector: negative window or tolerance");
}

bool SettlingDetector::calm(const SettlingCheck& c) const {
  const double tol = criteria_.speed_tolerance_mps;
  return c.max_receding_mps <= tol && c.max_approaching_mps <= tol && c.max_closing_mps <= tol;
}

bool SettlingDetector::same_partition(const SettlingCheck& a, const SettlingCheck& b) const {
  double total = 0;
  for (double m : b.population_mass_kg) total += m;
  for (std::size_t p = 0; p < 4; ++p) {
    if (std::abs(a.population_mass_kg[p] - b.population_mass_kg[p]) >
        criteria_.mass_tolerance * total)
      return false;
  }
  // The largest and second largest fragment must exist in both or neither; power-law and
  // sub-resolution counts may drift by the count tolerance (stray particles shed and re-caught).
  for (std::size_t p = 0; p < 2; ++p)
    if (a.population_fragments[p] != b.population_fragments[p]) return false;
  for (std::size_t p = 2; p < 4; ++p) {
    const double na = double(a.population_fragments[p]), nb = double(b.population_fragments[p]);
    if (std::abs(na - nb) > std::max(double(criteria_.count_floor), criteria_.count_tolerance * nb))
      return false;
  }
  return true;
}

const SettlingVerdict& SettlingDetector::add(const SettlingCheck& check) {
  if (!history_.empty() && !(check.time_s > history_.back().time_s))
    throw std::invalid_argument("SettlingDetector: check times must increase");
  history_.push_back(check);
  SettlingVerdict v;
  v.time_s = check.time_s;
  const double tol = criteria_.speed_tolerance_mps;
  if (!calm(check)) {
    // The dominant motion names the state.
    if (check.max_receding_mps > tol && check.max_receding_mps >= check.max_approaching_mps) {
      v.state = SettlingState::separating;
      v.reason = NotSettledReason::in_contact_receding;
    } else if (check.max_approaching_mps > tol) {
      v.state = SettlingState::contact;
      v.reason = NotSettledReason::in_contact_compacting;
    } else {
      v.state = SettlingState::approaching;
      v.reason = NotSettledReason::fragments_approaching;
    }
    verdict_ = v;
    return verdict_;
  }
  // The calm, unchanged stretch ending at this check: walk back while checks are calm and
  // their partition is within tolerance of this one.
  std::size_t first = history_.size() - 1;
  while (first > 0 && calm(history_[first - 1]) && same_partition(history_[first - 1], check))
    --first;
  v.calm_since_s = history_[first].time_s;
  const double calm_for = check.time_s - v.calm_since_s;
  // Relative slack so that window / interval checks land on the window despite rounding.
  const bool window_done = calm_for >= criteria_.window_s * (1 - 1e-9);
  if (window_done && check.time_s >= criteria_.minimum_time_s * (1 - 1e-9)) {
    v.state = SettlingState::settled;
    v.reason = NotSettledReason::none;
  } else if (first > 0 && calm(history_[first - 1])) {
    // The stretch was cut short by the populations moving, not by motion: they still change.
    v.state = SettlingState::changing;
    v.reason = NotSettledReason::partition_changing;
  } else {
    v.state = SettlingState::settling;
    v.reason = NotSettledReason::window_incomplete;
  }
  verdict_ = v;
  return verdict_;
}

}  // namespace fourpop
