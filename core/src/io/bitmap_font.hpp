#pragma once
// A built-in 5×7 bitmap font (with a descender row) for figure annotations, so pictures need no
// font library. Covers ASCII letters, digits, common punctuation and φ (UTF-8); anything else is
// drawn as '?'.
#include <string_view>

#include "canvas.hpp"

namespace fourpop {

inline constexpr int kGlyphWidth = 5;      // pixels at scale 1
inline constexpr int kGlyphAdvance = 6;    // glyph plus one column of spacing
inline constexpr int kGlyphCapHeight = 7;  // rows above the baseline
inline constexpr int kGlyphHeight = 8;     // with the descender row

enum class TextDirection { horizontal, upwards };  // upwards: rotated 90° anticlockwise

// Width of `text` along its direction, in pixels, at integer `scale`.
int text_length_px(std::string_view text, int scale);

// Draws `text` with its top-left corner (for upwards text: bottom-left, reading upwards) at
// (column, row); each font pixel is a scale×scale block.
void draw_text(Canvas& canvas, std::string_view text, int column, int row, int scale, Rgb colour,
               TextDirection direction = TextDirection::horizontal);

}  // namespace fourpop
