#pragma once
// Text for the snapshot figures of render.cpp: drawn with Cairo (fontconfig and FreeType, in
// DejaVu Sans, anti-aliased) and blended onto the figure's canvas. Sizes are given as an integer
// scale, the cap height being kGlyphCapHeight · scale pixels, so that render.cpp's layout can
// reserve bands for text without measuring it.
#include <string_view>

#include "canvas.hpp"

namespace fourpop {

inline constexpr int kGlyphCapHeight = 7;  // pixels above the baseline at scale 1
inline constexpr int kGlyphHeight = 9;     // with the descenders

enum class TextDirection { horizontal, upwards };  // upwards: rotated 90° anticlockwise

// Width of `text` (UTF-8) along its direction, in pixels, at `scale`.
int text_length_px(std::string_view text, int scale);

// Draws `text` with the top-left corner of its box (for upwards text: bottom-left, reading
// upwards) at (column, row), the box being text_length_px × kGlyphHeight · scale.
void draw_text(Canvas& canvas, std::string_view text, int column, int row, int scale, Rgb colour,
               TextDirection direction = TextDirection::horizontal);

}  // namespace fourpop
