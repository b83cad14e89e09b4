#include "fourpop/analysis/guttler_classes.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace fourpop {

void validate_tolerances(const ClassificationTolerances& t) {
  auto fraction = [](double value, const char* name) {
    if (!(value > 0 && value < 1)) {
      throw std::invalid_argument(std::string("classification tolerance ") + name +
                                  " must lie in (0, 1)");
    }
  };
  fraction(t.mass_tolerance, "mass_tolerance");
  fraction(t.debris_mass_tolerance, "debris_mass_tolerance");
  fraction(t.erosion_mass_fraction, "erosion_mass_fraction");
  fraction(t.accretion_fraction, "accretion_fraction");
  if (!(t.debris_mass_tolerance < t.mass_tolerance)) {
    throw std::invalid_argument(
        "classification tolerance debris_mass_tolerance must be below mass_tolerance");
  }
}

Classification classify_outcome(const ClassificationInput& in, const ClassificationTolerances& t) {
  validate_tolerances(t);
  // Table 3 assumes m_t >= m_p: name the heavier body the target.
  double m_t = in.target_mass_kg, m_p = in.projectile_mass_kg;
  double phi_t = in.target_filling_factor, phi_p = in.projectile_filling_factor;
  const bool swapped = m_p > m_t;
  if (swapped) {
    std::swap(m_t, m_p);
    std::swap(phi_t, phi_p);
  }
  if (!(m_t > 0 && m_p > 0)) {
    throw std::invalid_argument("classify_outcome: both bodies need a positive mass");
  }
  const double m_total = m_t + m_p;
  const double m1 = in.largest.mass_kg, m2 = in.second.mass_kg;

  Classification c;
  c.mass_tolerance = t.mass_tolerance;
  c.max_ejected_particles = t.max_ejected_particles;
  c.debris_mass_tolerance = t.debris_mass_tolerance;
  c.erosion_mass_fraction = t.erosion_mass_fraction;
  c.accretion_fraction = t.accretion_fraction;

  // Debris: everything outside the two largest fragments, and a second fragment too light to be
  // a bouncing partner.
  const bool second_is_body = m2 > t.debris_mass_tolerance * m_total;
  double debris_mass = in.power_law.mass_kg + in.sub_resolution.mass_kg + in.removed_mass_kg;
  std::uint64_t debris_particles =
      in.power_law.particles + in.sub_resolution.particles + in.removed_particles;
  if (!second_is_body) {
    debris_mass += m2;
    debris_particles += in.second.particles;
  }
  const double debris_fraction = debris_mass / m_total;
  const bool debris =
      debris_fraction > t.debris_mass_tolerance || debris_particles > t.max_ejected_particles;
  const bool grown = m1 > m_t * (1 + t.mass_tolerance);
  const bool shrunk = m1 < m_t * (1 - t.mass_tolerance);
  const bool m1_equals_m_t = !grown && !shrunk;
  const bool m2_equals_m_p = std::abs(m2 - m_p) <= t.mass_tolerance * m_p;

  std::ostringstream why;
  why.precision(4);
  if (swapped) why << "projectile heavier than target: names swapped so m_t >= m_p; ";
  why << "m1/m_t = " << m1 / m_t << ", m2/m_p = " << m2 / m_p << ", debris (m_pw + m_sr"
      << (in.removed_mass_kg > 0 ? " + removed" : "") << (second_is_body ? "" : " + m2")
      << ")/(m_t + m_p) = " << debris_fraction << " in " << debris_particles << " particles";
  if (!debris) {
    why << " (no debris: <= " << t.debris_mass_tolerance << " and <= " << t.max_ejected_particles
        << " particles); ";
    if (!second_is_body) {
      c.broad = BroadClass::sticking;
      c.guttler = GuttlerType::s1_s3;
      why << "one body remains: hit-and-stick S1-S3 (not separable by outcome)";
    } else if (grown) {
      // Seed §4.2: mass moved from the projectile to the target with one fragment remaining is
      // growth, "S4 with a growing target, but with one remaining fragment"; B2 is the case in
      // which the largest object loses mass. A chip off a projectile that stuck is no bounce.
      c.broad = BroadClass::sticking;
      c.guttler = GuttlerType::s4;
      why << "one other fragment remains but the largest fragment grew by " << (m1 - m_t) / m_p
          << " m_p: mass transfer S4 (growth with one remaining fragment, not a bounce)";
    } else if (m1_equals_m_t && m2_equals_m_p) {
      c.broad = BroadClass::bouncing;
      c.guttler = GuttlerType::b1;
      why << "two bodies with unchanged masses (within " << t.mass_tolerance
          << "): bouncing with compaction B1";
    } else {
      c.broad = BroadClass::bouncing;
      c.guttler = GuttlerType::b2;
      why << "two bodies, masses changed by more than " << t.mass_tolerance
          << ": bouncing with mass transfer B2";
    }
  } else {
    why << " (debris present); ";
    const bool bouncing_like = second_is_body && !grown && debris_fraction <= t.mass_tolerance;
    if (bouncing_like) {
      c.broad = BroadClass::fragmentation;
      c.guttler = GuttlerType::bouncing_fragmentation_transition;
      c.transition = true;
      why << "two bodies remain, m1 <= m_t and debris only just above the debris tolerance (<= "
          << t.mass_tolerance << "): bouncing-fragmentation transition";
    } else if (m1_equals_m_t) {
      c.broad = m1 >= m_t ? BroadClass::sticking : BroadClass::fragmentation;
      c.guttler = GuttlerType::sticking_fragmentation_transition;
      c.transition = true;
      why << "m1 = m_t within " << t.mass_tolerance << ": sticking-fragmentation transition";
    } else if (grown) {
      c.broad = BroadClass::sticking;  // docs/model.md §8: the largest fragment grew
      const double accreted = (m1 - m_t) / m_p;
      if (m2 > 0 && in.power_law.mass_kg > 0 && accreted < t.accretion_fraction) {
        c.guttler = GuttlerType::f3;
        why << "m1 > m_t but the largest fragment gained only " << accreted << " m_p (< "
            << t.accretion_fraction
            << ") with a second fragment and power-law fragments: fragmentation with mass "
               "transfer F3 (growth, so broad class STICKING)";
      } else {
        c.guttler = GuttlerType::s4;
        why << "m1 > m_t, largest fragment gained " << accreted << " m_p: mass transfer S4";
      }
    } else {
      c.broad = BroadClass::fragmentation;
      if (m1 >= (1 - t.erosion_mass_fraction) * m_t) {
        c.guttler = GuttlerType::f2;
        why << "m1 < m_t but >= " << 1 - t.erosion_mass_fraction << " m_t: erosion F2";
      } else {
        c.guttler = GuttlerType::f1;
        why << "m1 < " << 1 - t.erosion_mass_fraction << " m_t: fragmentation F1";
      }
    }
  }
  // Table 3 expects compaction (φ1 > φ_t, φ2 > φ_p); reported, not used to decide.
  why << "; phi1 = " << in.largest.filling_factor_mean << " vs phi_t = " << phi_t;
  if (in.second.mass_kg > 0) {
    why << ", phi2 = " << in.second.filling_factor_mean << " vs phi_p = " << phi_p;
  }
  c.reason = why.str();
  return c;
}

}  // namespace fourpop
