#include "fourpop/io/render.hpp"

#include <png.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "canvas.hpp"
#include "figure_text.hpp"
#include "fourpop/error.hpp"

namespace fourpop {
namespace {

constexpr Rgb kInk = {0, 0, 0};
constexpr Rgb kFrame = {90, 90, 90};

// Integer magnification of the 5×7 font: scale 2 on the default 1000×700 picture.
int text_scale(const RenderOptions& options) {
  return std::max(
      1,
      static_cast<int>(std::lround(std::min(options.height_px / 350.0, options.width_px / 500.0))));
}

struct Layout {
  int scale = 1, title_scale = 1, pad = 0;
  int plot_left = 0, plot_top = 0, plot_right = 0, plot_bottom = 0;
  int bar_left = 0, bar_top = 0, bar_right = 0, bar_bottom = 0;
  int footer_top = 0;
};

// Fixed bands around the plot: title above, colour bar to the right, scale bar and caption
// below, so annotations never cover particles.
Layout layout_for(const RenderOptions& options) {
  Layout layout;
  layout.scale = text_scale(options);
  layout.title_scale = layout.scale + 1;
  const int s = layout.scale;
  layout.pad = 6 * s;
  const int title_band = kGlyphHeight * layout.title_scale + 2 * layout.pad;
  const int footer_band = (kGlyphHeight + 6) * s + 2 * layout.pad + 6 * s;
  const int bar_width = 12 * s;
  const int tick_length = 3 * s;
  const int tick_label_width = text_length_px("0.00", s) + 2 * s;
  const int right_band = layout.pad + bar_width + tick_length + s + tick_label_width +
                         2 * layout.pad + kGlyphHeight * s + layout.pad;
  layout.plot_left = layout.pad;
  layout.plot_top = title_band;
  layout.plot_right = options.width_px - right_band;
  layout.plot_bottom = options.height_px - footer_band;
  layout.bar_left = layout.plot_right + 2 * layout.pad;
  layout.bar_right = layout.bar_left + bar_width;
  const int plot_height = layout.plot_bottom - layout.plot_top;
  layout.bar_top = layout.plot_top + plot_height / 8;
  layout.bar_bottom = layout.plot_bottom - plot_height / 8;
  layout.footer_top = layout.plot_bottom;
  return layout;
}

void validate(const ParticleSet& particles, const RenderOptions& options) {
  if (options.width_px < 300 || options.width_px > 20000)
    throw SpecError("render.width_px", "must be in [300, 20000] pixels");
  if (options.height_px < 200 || options.height_px > 20000)
    throw SpecError("render.height_px", "must be in [200, 20000] pixels");
  if (!(options.slab_half_thickness_m >= 0) || !std::isfinite(options.slab_half_thickness_m))
    throw SpecError("render.slab_half_thickness_m", "must be >= 0 m (0 = median smoothing length)");
  if (!(options.view_half_width_m >= 0) || !std::isfinite(options.view_half_width_m))
    throw SpecError("render.view_half_width_m", "must be >= 0 m (0 = fit the particles)");
  if (!(options.filling_factor_low >= 0 &&
        options.filling_factor_low < options.filling_factor_high &&
        options.filling_factor_high <= 1))
    throw SpecError("render.filling_factor_low",
                    "colour bar range must satisfy 0 <= low < high <= 1");
  if (particles.size() == 0) throw std::invalid_argument("render: the particle set is empty");
}

double median(std::vector<double> values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

// 1, 2 or 5 times a power of ten, the largest not above `value`.
double nice_length_below(double value) {
  const double decade = std::pow(10.0, std::floor(std::log10(value)));
  for (double mantissa : {5.0, 2.0, 1.0})
    if (mantissa * decade <= value * (1 + 1e-9)) return mantissa * decade;
  return decade;
}

std::string format_fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// "5 cm", "2 mm", "1 m": the unit that keeps the number between 1 and 999.
std::string format_length(double metres) {
  const auto print = [](double value, const char* unit) {
    char text[64];
    std::snprintf(text, sizeof text, "%g %s", value, unit);
    return std::string(text);
  };
  if (metres >= 1) return print(metres, "m");
  if (metres >= 0.01) return print(std::round(metres * 1e4) / 1e2, "cm");
  if (metres >= 0.001) return print(std::round(metres * 1e5) / 1e2, "mm");
  return print(std::round(metres * 1e8) / 1e2, "um");
}

// Colour bar ticks: a step of 1, 2 or 5 × 10^k giving 4 to 10 ticks inside [low, high].
std::vector<double> colour_bar_ticks(double low, double high, int& decimals) {
  const double span = high - low;
  double step = std::pow(10.0, std::ceil(std::log10(span)));
  while (span / step < 4) {
    const double smaller[] = {step / 2, step / 5, step / 10};
    for (double candidate : smaller)
      if (span / candidate >= 4) {
        step = candidate;
        break;
      }
    if (span / step < 4) step /= 10;
  }
  decimals = std::max(0, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
  std::vector<double> ticks;
  for (double tick = std::ceil(low / step - 1e-9) * step; tick <= high + step * 1e-9; tick += step)
    ticks.push_back(std::abs(tick) < step * 1e-9 ? 0.0 : tick);
  return ticks;
}

// --- PNG through libpng. libpng reports errors by longjmp, so the functions that call it keep
// only trivially destructible locals and report failure through `message`. ---

struct PngErrorText {
  char message[256] = {};
};

void png_error_to_text(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngErrorText*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}

void png_warning_ignored(png_structp, png_const_charp) {}

bool write_png_file(std::FILE* file, int width, int height, png_bytep* rows, PngErrorText* error) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, error, png_error_to_text, png_warning_ignored);
  if (png == nullptr) {
    std::snprintf(error->message, sizeof error->message, "cannot initialise libpng");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

// Reads the image as 8-bit RGB into rgb (resized by the caller once the size is known through
// `allocate`, which lives outside this frame so no destructor is skipped by a longjmp).
bool read_png_file(std::FILE* file, RgbImage* image, PngErrorText* error) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, error, png_error_to_text, png_warning_ignored);
  if (png == nullptr) {
    std::snprintf(error->message, sizeof error->message, "cannot initialise libpng");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, file);
  png_read_png(png, info,
               PNG_TRANSFORM_STRIP_16 | PNG_TRANSFORM_PACKING | PNG_TRANSFORM_EXPAND |
                   PNG_TRANSFORM_STRIP_ALPHA | PNG_TRANSFORM_GRAY_TO_RGB,
               nullptr);
  const png_uint_32 width = png_get_image_width(png, info);
  const png_uint_32 height = png_get_image_height(png, info);
  if (png_get_channels(png, info) != 3 || png_get_bit_depth(png, info) != 8) {
    std::snprintf(error->message, sizeof error->message, "unsupported PNG pixel format");
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_bytepp rows = png_get_rows(png, info);
  image->width_px = static_cast<int>(width);
  image->height_px = static_cast<int>(height);
  image->rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (png_uint_32 row = 0; row < height; ++row)
    std::memcpy(&image->rgb[static_cast<std::size_t>(row) * width * 3], rows[row],
                static_cast<std::size_t>(width) * 3);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

void save_png(const Canvas& canvas, const std::string& png_path) {
  std::FILE* file = std::fopen(png_path.c_str(), "wb");
  if (file == nullptr)
    throw std::runtime_error("render " + png_path +
                             ": cannot open for writing: " + std::strerror(errno));
  std::vector<png_bytep> rows(static_cast<std::size_t>(canvas.height()));
  // libpng takes non-const rows but only reads them when writing.
  auto* pixels = const_cast<std::uint8_t*>(canvas.rgb().data());
  for (int row = 0; row < canvas.height(); ++row)
    rows[static_cast<std::size_t>(row)] =
        pixels + static_cast<std::size_t>(row) * static_cast<std::size_t>(canvas.width()) * 3;
  PngErrorText error;
  const bool written = write_png_file(file, canvas.width(), canvas.height(), rows.data(), &error);
  const bool closed = std::fclose(file) == 0;
  if (!written || !closed) {
    std::error_code ignored;
    std::filesystem::remove(png_path, ignored);
    throw std::runtime_error("render " + png_path + ": cannot write PNG: " +
                             (written ? std::string("close failed") : std::string(error.message)));
  }
}

// --- the figure ---

// Sub-pixels per pixel along each axis: disc edges are averaged over 2×2 samples, so outlines
// are smooth while a pixel inside one particle's disc keeps that particle's exact colour.
constexpr int kSupersampling = 2;

void draw_particles(Canvas& canvas, const ParticleSet& particles, double matrix_density_kgpm3,
                    const CutProjection& projection, const RenderOptions& options) {
  constexpr int k = kSupersampling;
  const int width = projection.plot_width_px * k, height = projection.plot_height_px * k;
  Canvas samples(width, height, options.background);
  // Per sample, the squared distance from the cut-plane point to the particle drawn there: the
  // nearest particle in 3D wins, so the picture is a nearest-neighbour map of the cut plane.
  std::vector<double> nearest(static_cast<std::size_t>(width) * static_cast<std::size_t>(height),
                              std::numeric_limits<double>::infinity());
  const double metres_per_sample = projection.metres_per_pixel / k;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    const double dz = particles.z[i] - projection.z_centre_m;
    if (!(std::abs(dz) < projection.slab_half_thickness_m)) continue;
    const double h = particles.smoothing_length[i];
    if (!(h > 0)) continue;
    // Sample coordinates of the particle centre within the plot.
    const double column_centre =
        (projection.column_of(particles.x[i]) - projection.plot_left_px) * k;
    const double row_centre = (projection.row_of(particles.y[i]) - projection.plot_top_px) * k;
    const double radius = h / metres_per_sample;
    const int c0 = std::max(0, static_cast<int>(std::floor(column_centre - radius)));
    const int c1 = std::min(width - 1, static_cast<int>(std::ceil(column_centre + radius)));
    const int r0 = std::max(0, static_cast<int>(std::floor(row_centre - radius)));
    const int r1 = std::min(height - 1, static_cast<int>(std::ceil(row_centre + radius)));
    if (c0 > c1 || r0 > r1) continue;
    // φ = ρ/ρ_s (docs/model.md §5).
    const Rgb colour = filling_factor_colour(particles.density[i] / matrix_density_kgpm3, options);
    for (int row = r0; row <= r1; ++row) {
      const double dy = (row + 0.5 - row_centre) * metres_per_sample;
      for (int column = c0; column <= c1; ++column) {
        const double dx = (column + 0.5 - column_centre) * metres_per_sample;
        const double in_plane = dx * dx + dy * dy;
        if (in_plane >= h * h) continue;
        double& best = nearest[static_cast<std::size_t>(row) * width + column];
        const double distance = in_plane + dz * dz;
        if (distance < best) {
          best = distance;
          samples.set(column, row, colour);
        }
      }
    }
  }
  for (int row = 0; row < projection.plot_height_px; ++row)
    for (int column = 0; column < projection.plot_width_px; ++column) {
      int sum[3] = {0, 0, 0};
      for (int sy = 0; sy < k; ++sy)
        for (int sx = 0; sx < k; ++sx) {
          const Rgb sample = samples.get(column * k + sx, row * k + sy);
          for (int c = 0; c < 3; ++c) sum[c] += sample[c];
        }
      Rgb mean{};
      for (int c = 0; c < 3; ++c)
        mean[c] = static_cast<std::uint8_t>((sum[c] + k * k / 2) / (k * k));
      canvas.set(projection.plot_left_px + column, projection.plot_top_px + row, mean);
    }
}

void draw_colour_bar(Canvas& canvas, const Layout& layout, const RenderOptions& options) {
  const int s = layout.scale;
  const double low = options.filling_factor_low, high = options.filling_factor_high;
  const int top = layout.bar_top, bottom = layout.bar_bottom;
  for (int row = top; row < bottom; ++row) {
    const double u = (bottom - 1 - row + 0.5) / static_cast<double>(bottom - top);
    canvas.fill_rect(layout.bar_left, row, layout.bar_right, row + 1, viridis_colour(u));
  }
  canvas.frame_rect(layout.bar_left - 1, top - 1, layout.bar_right + 1, bottom + 1, kInk);

  int decimals = 1;
  const auto ticks = colour_bar_ticks(low, high, decimals);
  int label_right = layout.bar_right;
  for (double tick : ticks) {
    const double u = (tick - low) / (high - low);
    const int row = static_cast<int>(std::lround(bottom - u * (bottom - top)));
    canvas.fill_rect(layout.bar_right, row - s / 2, layout.bar_right + 3 * s, row - s / 2 + s,
                     kInk);
    const std::string label = format_fixed(tick, decimals);
    const int label_left = layout.bar_right + 6 * s;
    draw_text(canvas, label, label_left, row - (kGlyphCapHeight * s) / 2, s, kInk);
    label_right = std::max(label_right, label_left + text_length_px(label, s));
  }
  const std::string name = "filling factor φ";
  const int name_length = text_length_px(name, s);
  draw_text(canvas, name, label_right + 2 * layout.pad / 2 + s,
            (top + bottom) / 2 + name_length / 2, s, kInk, TextDirection::upwards);
}

void draw_scale_bar(Canvas& canvas, const Layout& layout, const CutProjection& projection) {
  const int s = layout.scale;
  const double length_m =
      nice_length_below(0.2 * projection.plot_width_px * projection.metres_per_pixel);
  const int length_px = static_cast<int>(std::lround(length_m / projection.metres_per_pixel));
  const int left = layout.plot_left + 2 * s;
  const int bar_row = layout.footer_top + layout.pad + (kGlyphHeight + 3) * s;
  canvas.fill_rect(left, bar_row, left + length_px, bar_row + s, kInk);
  canvas.fill_rect(left, bar_row - 2 * s, left + s, bar_row + 3 * s, kInk);
  canvas.fill_rect(left + length_px - s, bar_row - 2 * s, left + length_px, bar_row + 3 * s, kInk);
  const std::string label = format_length(length_m);
  draw_text(canvas, label, left + (length_px - text_length_px(label, s)) / 2,
            bar_row - (kGlyphHeight + 2) * s, s, kInk);
}

void draw_caption(Canvas& canvas, const Layout& layout, const CutProjection& projection) {
  const int s = layout.scale;
  const std::string caption = "x-y cut through the centre of mass, |z - z_cm| < " +
                              format_length(projection.slab_half_thickness_m);
  const int right = layout.plot_right;
  draw_text(canvas, caption, right - text_length_px(caption, s),
            layout.footer_top + layout.pad + (kGlyphHeight + 3) * s - kGlyphCapHeight * s / 2, s,
            kInk);
}

}  // namespace

Rgb filling_factor_colour(double filling_factor, const RenderOptions& options) {
  return viridis_colour((filling_factor - options.filling_factor_low) /
                        (options.filling_factor_high - options.filling_factor_low));
}

double CutProjection::column_of(double x_m) const {
  return plot_left_px + 0.5 * plot_width_px + (x_m - x_centre_m) / metres_per_pixel;
}

double CutProjection::row_of(double y_m) const {
  return plot_top_px + 0.5 * plot_height_px - (y_m - y_centre_m) / metres_per_pixel;
}

Rgb RgbImage::pixel(int column, int row) const {
  if (column < 0 || row < 0 || column >= width_px || row >= height_px)
    throw std::out_of_range("RgbImage::pixel outside the picture");
  const std::size_t p = (static_cast<std::size_t>(row) * width_px + column) * 3;
  return {rgb[p], rgb[p + 1], rgb[p + 2]};
}

CutProjection cut_projection(const ParticleSet& particles, const RenderOptions& options) {
  validate(particles, options);
  const Layout layout = layout_for(options);
  CutProjection projection;
  projection.plot_left_px = layout.plot_left;
  projection.plot_top_px = layout.plot_top;
  projection.plot_width_px = layout.plot_right - layout.plot_left;
  projection.plot_height_px = layout.plot_bottom - layout.plot_top;

  double mass = 0, mx = 0, my = 0, mz = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    mass += particles.mass[i];
    mx += particles.mass[i] * particles.x[i];
    my += particles.mass[i] * particles.y[i];
    mz += particles.mass[i] * particles.z[i];
  }
  if (!(mass > 0)) throw std::invalid_argument("render: total particle mass is not positive");
  projection.x_centre_m = mx / mass;
  projection.y_centre_m = my / mass;
  projection.z_centre_m = mz / mass;
  projection.slab_half_thickness_m = options.slab_half_thickness_m > 0
                                         ? options.slab_half_thickness_m
                                         : median(particles.smoothing_length);

  if (options.view_half_width_m > 0) {
    projection.metres_per_pixel = 2 * options.view_half_width_m / projection.plot_width_px;
    return projection;
  }
  // Fit the slab's discs, with a margin, in the plot at equal scale in x and y.
  double half_x = 0, half_y = 0;
  bool any = false;
  for (int pass = 0; pass < 2 && !any; ++pass)
    for (std::size_t i = 0; i < particles.size(); ++i) {
      const bool in_slab =
          std::abs(particles.z[i] - projection.z_centre_m) < projection.slab_half_thickness_m;
      if (pass == 0 && !in_slab) continue;  // the second pass, for an empty slab, takes all
      const double h = std::max(particles.smoothing_length[i], 0.0);
      half_x = std::max(half_x, std::abs(particles.x[i] - projection.x_centre_m) + h);
      half_y = std::max(half_y, std::abs(particles.y[i] - projection.y_centre_m) + h);
      any = true;
    }
  const double margin = 1.06;
  projection.metres_per_pixel = margin * std::max(2 * half_x / projection.plot_width_px,
                                                  2 * half_y / projection.plot_height_px);
  if (!(projection.metres_per_pixel > 0) || !std::isfinite(projection.metres_per_pixel))
    throw std::invalid_argument("render: particles have no extent in the x-y plane");
  return projection;
}

void render_cut_png(const ParticleSet& particles, double matrix_density_kgpm3,
                    const RenderOptions& options, const std::string& png_path) {
  if (!(matrix_density_kgpm3 > 0))
    throw SpecError("render.matrix_density_kgpm3", "must be > 0 kg/m³");
  const CutProjection projection = cut_projection(particles, options);
  const Layout layout = layout_for(options);
  Canvas canvas(options.width_px, options.height_px, options.background);

  draw_particles(canvas, particles, matrix_density_kgpm3, projection, options);
  canvas.frame_rect(layout.plot_left - 1, layout.plot_top - 1, layout.plot_right + 1,
                    layout.plot_bottom + 1, kFrame);
  draw_colour_bar(canvas, layout, options);
  draw_scale_bar(canvas, layout, projection);
  draw_caption(canvas, layout, projection);
  if (!options.title.empty()) {
    const int length = text_length_px(options.title, layout.title_scale);
    draw_text(canvas, options.title, (layout.plot_left + layout.plot_right - length) / 2,
              layout.pad, layout.title_scale, kInk);
  }
  save_png(canvas, png_path);
}

RgbImage read_png_rgb(const std::string& png_path) {
  std::FILE* file = std::fopen(png_path.c_str(), "rb");
  if (file == nullptr)
    throw std::runtime_error("png " + png_path + ": cannot open: " + std::strerror(errno));
  RgbImage image;
  PngErrorText error;
  const bool read = read_png_file(file, &image, &error);
  std::fclose(file);
  if (!read) throw std::runtime_error("png " + png_path + ": " + error.message);
  return image;
}

}  // namespace fourpop
