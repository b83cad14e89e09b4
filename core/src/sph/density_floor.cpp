#include "fourpop/sph/density_floor.hpp"

#include <algorithm>

namespace fourpop {

void apply_density_floor(ParticleSet& p, double unit_self_weight,
                         std::span<const std::uint8_t> prescribed) {
  const std::size_t n = p.size();
#pragma omp for schedule(static) nowait
  for (std::size_t i = 0; i < n; ++i)
    if (prescribed.empty() || !prescribed[i])
      p.density[i] =
          std::max(p.density[i], density_floor(p.mass[i], p.smoothing_length[i], unit_self_weight));
}

}  // namespace fourpop
