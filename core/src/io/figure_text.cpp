#include "figure_text.hpp"

#include <cairo.h>

#include <cmath>
#include <memory>
#include <string>

namespace fourpop {
namespace {

constexpr const char* kFont = "DejaVu Sans";
constexpr double kCapHeightPerEm = 0.73;  // DejaVu Sans: cap height 1493 of 2048 units

using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using Context = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

Context text_context(cairo_surface_t* surface, int scale) {
  Context cr(cairo_create(surface), cairo_destroy);
  cairo_select_font_face(cr.get(), kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr.get(), kGlyphCapHeight * scale / kCapHeightPerEm);
  return cr;
}

}  // namespace

int text_length_px(std::string_view text, int scale) {
  Surface surface(cairo_image_surface_create(CAIRO_FORMAT_A8, 1, 1), cairo_surface_destroy);
  Context cr = text_context(surface.get(), scale);
  const std::string s(text);
  cairo_text_extents_t extents;
  cairo_text_extents(cr.get(), s.c_str(), &extents);
  return static_cast<int>(std::ceil(extents.x_advance));
}

void draw_text(Canvas& canvas, std::string_view text, int column, int row, int scale, Rgb colour,
               TextDirection direction) {
  const int length = text_length_px(text, scale) + 2;
  const int height = kGlyphHeight * scale + 2;
  const bool upwards = direction == TextDirection::upwards;
  const int w = upwards ? height : length, h = upwards ? length : height;
  // The glyphs' coverage in an alpha mask the size of the text box.
  Surface mask(cairo_image_surface_create(CAIRO_FORMAT_A8, w, h), cairo_surface_destroy);
  Context cr = text_context(mask.get(), scale);
  const double baseline = kGlyphCapHeight * scale + 1;
  if (upwards) {
    cairo_translate(cr.get(), baseline, h - 1);
    cairo_rotate(cr.get(), -M_PI / 2);
    cairo_move_to(cr.get(), 0, 0);
  } else {
    cairo_move_to(cr.get(), 1, baseline);
  }
  const std::string s(text);
  cairo_show_text(cr.get(), s.c_str());
  cairo_surface_flush(mask.get());
  // Blend `colour` into the canvas by that coverage.
  const unsigned char* data = cairo_image_surface_get_data(mask.get());
  const int stride = cairo_image_surface_get_stride(mask.get());
  const int left = column, top = upwards ? row - h : row;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int a = data[y * stride + x];
      if (a == 0) continue;
      const int cx = left + x, cy = top + y;
      if (cx < 0 || cy < 0 || cx >= canvas.width() || cy >= canvas.height()) continue;
      const Rgb under = canvas.get(cx, cy);
      Rgb out;
      for (int c = 0; c < 3; ++c)
        out[c] = static_cast<std::uint8_t>((under[c] * (255 - a) + colour[c] * a + 127) / 255);
      canvas.set(cx, cy, out);
    }
}

}  // namespace fourpop
