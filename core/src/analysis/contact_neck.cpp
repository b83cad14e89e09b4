#include "fourpop/analysis/contact_neck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "fourpop/material/registered_material_model.hpp"
#include "fourpop/neighbour/cell_list.hpp"
#include "fourpop/sph/deviatoric_stress.hpp"

namespace fourpop {

ContactSample sample_contact(const ParticleSet& p, const MaterialParameters& material,
                             double support_factor, double time_s, int threads,
                             const NeighbourList* list) {
  ContactSample sample;
  sample.time_s = time_s;
  sample.stored_elastic_energy_j = RunMaterialModel::stored_elastic_energy(p, material);
  const std::size_t n = p.size();
  if (n == 0) return sample;
  NeighbourList own;
  if (!list) {
    const double largest_h =
        *std::max_element(p.smoothing_length.begin(), p.smoothing_length.end());
    CellList cells;
    cells.build(p.x, p.y, p.z, support_factor * largest_h);
    cells.neighbours(p.x, p.y, p.z, p.smoothing_length, support_factor, threads, own);
    list = &own;
  }
  // A neck particle has a particle of the other body within the pair's support, the cell list's
  // own test (neighbour/cell_list.cpp), so that a Verlet list's extra skin pairs do not count.
  const double half_support = 0.5 * support_factor;
  double lowest = INFINITY, highest = -INFINITY;
  std::uint64_t neck = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(min                \
                                                                         : lowest)         \
    reduction(max                                                                          \
              : highest) reduction(+                                                       \
                                   : neck)
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = list->row(i);
    if (std::none_of(row.begin(), row.end(), [&](std::uint32_t j) {
          if (p.body[j] == p.body[i]) return false;
          const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
          const double support = half_support * (p.smoothing_length[i] + p.smoothing_length[j]);
          return dx * dx + dy * dy + dz * dz < support * support;
        }))
      continue;
    ++neck;
    const double strength = -RunMaterialModel::tensile_yield_strength(
        p.density[i] / material.matrix_density_kgpm3, material);
    lowest = std::min(lowest, p.pressure[i] / strength);
    highest =
        std::max(highest, (largest_deviator_eigenvalue(p.deviator(i)) - p.pressure[i]) / strength);
  }
  sample.neck_particles = neck;
  if (neck) {
    sample.min_pressure_over_tensile_strength = lowest;
    sample.max_tension_over_tensile_strength = highest;
  }
  return sample;
}

}  // namespace fourpop
