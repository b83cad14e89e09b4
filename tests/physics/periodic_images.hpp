#pragma once
// Test support: periodic boundaries by image (ghost) particles. The images are `prescribed`
// particles of the stepper whose whole state is copied from their originals before every rate
// evaluation, so an original near a periodic face sees the same neighbourhood as one inside.
#include <array>
#include <cstdint>
#include <vector>

#include "fourpop/sph/particles.hpp"

namespace fourpop::testing {

struct PeriodicImages {
  std::size_t first_image = 0;        // images are particles first_image .. size()
  std::vector<std::uint32_t> source;  // image k copies particle source[k]
  std::vector<std::array<double, 3>> shift;

  // Copies the originals' state into their images (positions shifted by the period).
  void refresh(ParticleSet& p) const {
    for (std::size_t k = 0; k < source.size(); ++k) {
      const std::size_t i = first_image + k, s = source[k];
      for_each_real_array_pair(p, p, [i, s](auto& a, const auto&) { a[i] = a[s]; });
      p.x[i] += shift[k][0];
      p.y[i] += shift[k][1];
      p.z[i] += shift[k][2];
    }
  }
};

// Appends images of particles [0, real) for the periodic axes of the box [0, L) (per axis),
// keeping those within `margin` of the box. Images of images are not needed: the 26 shifts
// cover edges and corners.
inline PeriodicImages add_periodic_images(ParticleSet& p, std::size_t real,
                                          const std::array<double, 3>& box,
                                          const std::array<bool, 3>& periodic, double margin) {
  PeriodicImages images;
  images.first_image = p.size();
  for (int sx = -1; sx <= 1; ++sx)
    for (int sy = -1; sy <= 1; ++sy)
      for (int sz = -1; sz <= 1; ++sz) {
        if (sx == 0 && sy == 0 && sz == 0) continue;
        if ((sx && !periodic[0]) || (sy && !periodic[1]) || (sz && !periodic[2])) continue;
        const std::array<double, 3> shift{sx * box[0], sy * box[1], sz * box[2]};
        for (std::size_t i = 0; i < real; ++i) {
          const double pos[3] = {p.x[i] + shift[0], p.y[i] + shift[1], p.z[i] + shift[2]};
          bool keep = true;
          for (int a = 0; a < 3; ++a)
            if (periodic[std::size_t(a)] &&
                (pos[a] < -margin || pos[a] >= box[std::size_t(a)] + margin))
              keep = false;
          if (!keep) continue;
          images.source.push_back(std::uint32_t(i));
          images.shift.push_back(shift);
          p.push_back_from(p, i);
        }
      }
  images.refresh(p);
  return images;
}

}  // namespace fourpop::testing
