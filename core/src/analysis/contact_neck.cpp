#include "fourpop/analysis/contact_neck.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "fourpop/material/registered_material_model.hpp"
#include "fourpop/neighbour/cell_list.hpp"
#include "fourpop/sph/deviatoric_stress.hpp"

namespace fourpop {

ContactSample sample_contact(const ParticleSet& p, const MaterialParameters& material,
                             double support_factor, double time_s, int threads) {
  ContactSample sample;
  sample.time_s = time_s;
  sample.stored_elastic_energy_j = RunMaterialModel::stored_elastic_energy(p, material);
  const std::size_t n = p.size();
  if (n == 0) return sample;
  const double largest_h = *std::max_element(p.smoothing_length.begin(), p.smoothing_length.end());
  CellList cells;
  cells.build(p.x, p.y, p.z, support_factor * largest_h);
  NeighbourList list;
  cells.neighbours(p.x, p.y, p.z, p.smoothing_length, support_factor, threads, list);
  double lowest = INFINITY, highest = -INFINITY;
  for (std::size_t i = 0; i < n; ++i) {
    const auto row = list.row(i);
    if (std::none_of(row.begin(), row.end(),
                     [&](std::uint32_t j) { return p.body[j] != p.body[i]; }))
      continue;
    ++sample.neck_particles;
    const double strength = -RunMaterialModel::tensile_yield_strength(
        p.density[i] / material.matrix_density_kgpm3, material);
    lowest = std::min(lowest, p.pressure[i] / strength);
    highest =
        std::max(highest, (largest_deviator_eigenvalue(p.deviator(i)) - p.pressure[i]) / strength);
  }
  if (sample.neck_particles) {
    sample.min_pressure_over_tensile_strength = lowest;
    sample.max_tension_over_tensile_strength = highest;
  }
  return sample;
}

}  // namespace fourpop
