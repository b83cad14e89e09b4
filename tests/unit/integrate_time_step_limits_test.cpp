// docs/model.md §4, the Courant signal speed: c_l, or on the compaction branch the plastic wave
// speed sqrt(dΣ/dρ) = sqrt(Σ'(φ)/ρ_s) where that is larger.
#include <gtest/gtest.h>

#include <cmath>

#include "fourpop/integrate/time_step_limits.hpp"

namespace fourpop {
namespace {

const MaterialParameters kSio2 = material_preset(kDefaultMaterialPreset);
const CompactionLimit kDenseEnd = compaction_limit(kSio2);

double longitudinal_speed(double phi) {
  return std::sqrt(5.0 / 3.0 * bulk_modulus(phi, kSio2) / (phi * kSio2.matrix_density_kgpm3));
}

TEST(CourantSignalSpeed, PlasticWaveSpeedOnlyOnTheCompactionBranch) {
  const double phi = 0.45;
  const double plastic = std::sqrt(compressive_strength_slope(phi, kSio2) / 2000.0);
  // Elastic (φ below its branch's φc+): c_l, however small.
  EXPECT_EQ(courant_signal_speed(1.0, phi, on_compaction_curve(phi, 0.46), kSio2, kDenseEnd), 1.0);
  // On Σ (φ at its φc+): the plastic speed where it exceeds the given c_l.
  EXPECT_DOUBLE_EQ(courant_signal_speed(1.0, phi, on_compaction_curve(phi, phi), kSio2, kDenseEnd),
                   plastic);
  // Beyond φ_t there is no compaction, whatever the history says.
  EXPECT_EQ(courant_signal_speed(1.0, 0.57, on_compaction_curve(0.57, 0.5), kSio2, kDenseEnd), 1.0);
  // For the SiO2 dust the plastic speed stays below c_l up to φ_t (docs/numerics.md: 27 against
  // 36 m/s there), because Σ' < K(φ0′)/φ0′ below φ_t.
  for (double on_sigma : {0.36, 0.45, 0.55, kDenseEnd.filling_factor}) {
    const double c = longitudinal_speed(on_sigma);
    EXPECT_EQ(courant_signal_speed(c, on_sigma, on_compaction_curve(on_sigma, on_sigma), kSio2,
                                   kDenseEnd),
              c)
        << on_sigma;
  }
  EXPECT_NEAR(std::sqrt(compressive_strength_slope(kDenseEnd.filling_factor, kSio2) / 2000.0), 27.1,
              0.05);
  EXPECT_NEAR(longitudinal_speed(kDenseEnd.filling_factor), 36.3, 0.05);
}

}  // namespace
}  // namespace fourpop
