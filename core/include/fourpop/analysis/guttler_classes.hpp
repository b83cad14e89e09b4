#pragma once
// The CLASSIFIER (docs/model.md §8; seed §4.3, Table 3): maps the four populations onto the broad
// classes (STICKING / BOUNCING / FRAGMENTATION) and the Güttler et al. (2010) types. A pure
// function of the populations, the bodies before the collision and named tolerances; the fragment
// labeller (friends_of_friends) knows nothing of it.
#include <cstdint>

#include "fourpop/analysis/outcome.hpp"

namespace fourpop {

// Every comparison of the classification uses one of these; all are reported with the class.
struct ClassificationTolerances {
  // Two masses are "equal" (m1 = m_t, m2 = m_p) within this fraction of the reference mass; m1
  // within it of m_t is the sticking–fragmentation boundary (a transition).
  double mass_tolerance = 0.01;
  // Debris (power-law + sub-resolution + removed mass, and a second fragment lighter than the
  // debris tolerance) counts as absent only if it holds at most this many particles AND ...
  std::uint64_t max_ejected_particles = 10;
  // ... at most this fraction of the total mass m_t + m_p. Debris above this but at most
  // mass_tolerance of the total, next to two intact bodies, is the bouncing–fragmentation
  // transition. Must be below mass_tolerance.
  double debris_mass_tolerance = 1e-3;
  // F2 (erosion, m1 ≲ m_t) when m1 >= (1 − erosion_mass_fraction) m_t, else F1.
  double erosion_mass_fraction = 0.1;
  // F3 rather than S4 when the largest fragment grew by less than accretion_fraction · m_p and a
  // second fragment and power-law fragments exist.
  double accretion_fraction = 0.5;
};

// Throws std::invalid_argument for tolerances outside their ranges: all fractions in (0, 1),
// debris_mass_tolerance < mass_tolerance.
void validate_tolerances(const ClassificationTolerances& tolerances);

struct ClassificationInput {
  Population largest, second, power_law, sub_resolution;
  double removed_mass_kg = 0;
  std::uint64_t removed_particles = 0;
  // The bodies before the collision as the spec names them; the classifier renames them so that
  // m_t >= m_p (Table 3's convention).
  double target_mass_kg = 0, projectile_mass_kg = 0;
  double target_filling_factor = 0, projectile_filling_factor = 0;
};

Classification classify_outcome(const ClassificationInput& input,
                                const ClassificationTolerances& tolerances = {});

}  // namespace fourpop
