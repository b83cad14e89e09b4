#pragma once
// Pictures of the particle state: a slab cut through the centre of mass, coloured by filling
// factor, as in the figures of the four-population paper.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fourpop/sph/particles.hpp"

namespace fourpop {

using Rgb = std::array<std::uint8_t, 3>;

struct RenderOptions {
  int width_px = 1000;
  int height_px = 700;
  double slab_half_thickness_m = 0;  // 0 = auto: the median smoothing length
  double filling_factor_low = 0.1, filling_factor_high = 0.6;  // colour bar range
  std::string title;                                           // e.g. "t = 0.120 s"
  // Half the width of the field of view, m; 0 = auto: the slab's particles (with their discs)
  // fill the plot. Fixing it keeps the scale of a sequence of frames constant.
  double view_half_width_m = 0;
  Rgb background = {255, 255, 255};
};

// The perceptual colour map (viridis, van der Walt & Smith, CC0) at u in [0, 1] (clamped).
Rgb viridis_colour(double u);

// The colour of filling factor φ on the colour bar of `options` (clamped at its ends).
Rgb filling_factor_colour(double filling_factor, const RenderOptions& options);

// Where the cut lands in the picture: the plot area and the map from the x–y plane to pixels.
struct CutProjection {
  double x_centre_m = 0, y_centre_m = 0, z_centre_m = 0;  // centre of mass (centre of the plot)
  double metres_per_pixel = 1;
  double slab_half_thickness_m = 0;
  int plot_left_px = 0, plot_top_px = 0, plot_width_px = 0, plot_height_px = 0;
  // Pixel column of x and row of y (y grows upwards in the picture).
  double column_of(double x_m) const;
  double row_of(double y_m) const;
};

// The projection render_cut_png uses for these particles and options. Throws std::invalid_argument
// for an empty set or a picture too small for its annotations.
CutProjection cut_projection(const ParticleSet& particles, const RenderOptions& options);

// A cut through the centre of mass in the x–y plane (collision axis x horizontal), particles
// with |z − z_cm| < slab half-thickness drawn as discs of their smoothing length (where discs
// overlap, the particle whose centre is nearest the pixel wins), coloured by filling factor with
// a perceptual colour map and a labelled colour bar, a length scale bar, and the title. Writes an
// 8-bit RGB PNG. Throws std::runtime_error naming the path if it cannot be written.
void render_cut_png(const ParticleSet& particles, double matrix_density_kgpm3,
                    const RenderOptions& options, const std::string& png_path);

// An 8-bit RGB picture, rows from the top.
struct RgbImage {
  int width_px = 0, height_px = 0;
  std::vector<std::uint8_t> rgb;  // 3 bytes per pixel, row-major
  Rgb pixel(int column, int row) const;
};

// Reads any 8-bit PNG as RGB (for tests and tools). Throws std::runtime_error naming the path.
RgbImage read_png_rgb(const std::string& png_path);

}  // namespace fourpop
