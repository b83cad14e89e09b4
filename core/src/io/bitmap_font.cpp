#include "bitmap_font.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fourpop {
namespace {

// Each glyph is up to eight rows of five pixels ('#' ink, '.' paper), top row first, separated
// by spaces; row eight is the descender row and blank when left out.
struct GlyphSource {
  char32_t code;
  const char* rows;
};

constexpr GlyphSource kGlyphSources[] = {
    {U' ', "..... ..... ..... ..... ..... ..... ....."},
    {U'0', ".###. #...# #...# #...# #...# #...# .###."},
    {U'1', "..#.. .##.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'2', ".###. #...# ....# ...#. ..#.. .#... #####"},
    {U'3', "##### ...#. ..#.. ...#. ....# #...# .###."},
    {U'4', "...#. ..##. .#.#. #..#. ##### ...#. ...#."},
    {U'5', "##### #.... ####. ....# ....# #...# .###."},
    {U'6', "..##. .#... #.... ####. #...# #...# .###."},
    {U'7', "##### ....# ...#. ..#.. .#... .#... .#..."},
    {U'8', ".###. #...# #...# .###. #...# #...# .###."},
    {U'9', ".###. #...# #...# .#### ....# ...#. .##.."},
    {U'A', ".###. #...# #...# ##### #...# #...# #...#"},
    {U'B', "####. #...# #...# ####. #...# #...# ####."},
    {U'C', ".###. #...# #.... #.... #.... #...# .###."},
    {U'D', "###.. #..#. #...# #...# #...# #..#. ###.."},
    {U'E', "##### #.... #.... ####. #.... #.... #####"},
    {U'F', "##### #.... #.... ####. #.... #.... #...."},
    {U'G', ".###. #...# #.... #.### #...# #...# .####"},
    {U'H', "#...# #...# #...# ##### #...# #...# #...#"},
    {U'I', ".###. ..#.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'J', "..### ...#. ...#. ...#. ...#. #..#. .##.."},
    {U'K', "#...# #..#. #.#.. ##... #.#.. #..#. #...#"},
    {U'L', "#.... #.... #.... #.... #.... #.... #####"},
    {U'M', "#...# ##.## #.#.# #.#.# #...# #...# #...#"},
    {U'N', "#...# #...# ##..# #.#.# #..## #...# #...#"},
    {U'O', ".###. #...# #...# #...# #...# #...# .###."},
    {U'P', "####. #...# #...# ####. #.... #.... #...."},
    {U'Q', ".###. #...# #...# #...# #.#.# #..#. .##.#"},
    {U'R', "####. #...# #...# ####. #.#.. #..#. #...#"},
    {U'S', ".#### #.... #.... .###. ....# ....# ####."},
    {U'T', "##### ..#.. ..#.. ..#.. ..#.. ..#.. ..#.."},
    {U'U', "#...# #...# #...# #...# #...# #...# .###."},
    {U'V', "#...# #...# #...# #...# #...# .#.#. ..#.."},
    {U'W', "#...# #...# #...# #.#.# #.#.# #.#.# .#.#."},
    {U'X', "#...# #...# .#.#. ..#.. .#.#. #...# #...#"},
    {U'Y', "#...# #...# .#.#. ..#.. ..#.. ..#.. ..#.."},
    {U'Z', "##### ....# ...#. ..#.. .#... #.... #####"},
    {U'a', "..... ..... .###. ....# .#### #...# .####"},
    {U'b', "#.... #.... #.##. ##..# #...# #...# ####."},
    {U'c', "..... ..... .###. #.... #.... #...# .###."},
    {U'd', "....# ....# .##.# #..## #...# #...# .####"},
    {U'e', "..... ..... .###. #...# ##### #.... .###."},
    {U'f', "..##. .#..# .#... ###.. .#... .#... .#..."},
    {U'g', "..... ..... .#### #...# #...# .#### ....# .###."},
    {U'h', "#.... #.... #.##. ##..# #...# #...# #...#"},
    {U'i', "..#.. ..... .##.. ..#.. ..#.. ..#.. .###."},
    {U'j', "...#. ..... ..##. ...#. ...#. ...#. #..#. .##.."},
    {U'k', "#.... #.... #..#. #.#.. ##... #.#.. #..#."},
    {U'l', ".##.. ..#.. ..#.. ..#.. ..#.. ..#.. .###."},
    {U'm', "..... ..... ##.#. #.#.# #.#.# #...# #...#"},
    {U'n', "..... ..... #.##. ##..# #...# #...# #...#"},
    {U'o', "..... ..... .###. #...# #...# #...# .###."},
    {U'p', "..... ..... ####. #...# #...# ####. #.... #...."},
    {U'q', "..... ..... .##.# #..## #...# .#### ....# ....#"},
    {U'r', "..... ..... #.##. ##..# #.... #.... #...."},
    {U's', "..... ..... .###. #.... .###. ....# ####."},
    {U't', ".#... .#... ###.. .#... .#... .#..# ..##."},
    {U'u', "..... ..... #...# #...# #...# #..## .##.#"},
    {U'v', "..... ..... #...# #...# #...# .#.#. ..#.."},
    {U'w', "..... ..... #...# #...# #.#.# #.#.# .#.#."},
    {U'x', "..... ..... #...# .#.#. ..#.. .#.#. #...#"},
    {U'y', "..... ..... #...# #...# #...# .#### ....# .###."},
    {U'z', "..... ..... ##### ...#. ..#.. .#... #####"},
    {U'.', "..... ..... ..... ..... ..... .##.. .##.."},
    {U',', "..... ..... ..... ..... .##.. ..#.. .#..."},
    {U'=', "..... ..... ##### ..... ##### ..... ....."},
    {U'-', "..... ..... ..... ##### ..... ..... ....."},
    {U'+', "..... ..#.. ..#.. ##### ..#.. ..#.. ....."},
    {U':', "..... .##.. .##.. ..... .##.. .##.. ....."},
    {U'(', "...#. ..#.. .#... .#... .#... ..#.. ...#."},
    {U')', ".#... ..#.. ...#. ...#. ...#. ..#.. .#..."},
    {U'/', "..... ....# ...#. ..#.. .#... #.... ....."},
    {U'|', "..#.. ..#.. ..#.. ..#.. ..#.. ..#.. ..#.."},
    {U'<', "...#. ..#.. .#... #.... .#... ..#.. ...#."},
    {U'>', ".#... ..#.. ...#. ....# ...#. ..#.. .#..."},
    {U'%', "##... ##..# ...#. ..#.. .#... #..## ...##"},
    {U'_', "..... ..... ..... ..... ..... ..... #####"},
    {U'?', ".###. #...# ....# ...#. ..#.. ..... ..#.."},
    {U'φ', "..#.. ..#.. .###. #.#.# #.#.# .###. ..#.. ..#.."},
};

// One row per byte, bit 4 = leftmost column.
using GlyphRows = std::array<std::uint8_t, kGlyphHeight>;

GlyphRows parse_rows(const char* source) {
  GlyphRows rows{};
  int row = 0, column = 0;
  for (const char* c = source; *c != '\0'; ++c) {
    if (*c == ' ') {
      ++row;
      column = 0;
      continue;
    }
    if (*c == '#') rows[row] |= static_cast<std::uint8_t>(1u << (kGlyphWidth - 1 - column));
    ++column;
  }
  return rows;
}

const GlyphRows& glyph(char32_t code) {
  // Parsed once per call site of the table; the table is immutable, so this is thread-safe
  // (C++11 magic statics) and not shared mutable state.
  static const std::vector<std::pair<char32_t, GlyphRows>> glyphs = [] {
    std::vector<std::pair<char32_t, GlyphRows>> parsed;
    for (const auto& source : kGlyphSources)
      parsed.emplace_back(source.code, parse_rows(source.rows));
    return parsed;
  }();
  const GlyphRows* unknown = nullptr;
  for (const auto& [glyph_code, rows] : glyphs) {
    if (glyph_code == code) return rows;
    if (glyph_code == U'?') unknown = &rows;
  }
  return *unknown;
}

// Decodes UTF-8 leniently (a malformed byte becomes U+FFFD, drawn as '?').
std::vector<char32_t> code_points(std::string_view text) {
  std::vector<char32_t> codes;
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    int length = 1;
    char32_t code = byte;
    if (byte >= 0xF0) {
      length = 4;
      code = byte & 0x07u;
    } else if (byte >= 0xE0) {
      length = 3;
      code = byte & 0x0Fu;
    } else if (byte >= 0xC0) {
      length = 2;
      code = byte & 0x1Fu;
    } else if (byte >= 0x80) {
      length = 1;
      code = 0xFFFD;
    }
    if (i + static_cast<std::size_t>(length) > text.size()) {
      codes.push_back(0xFFFD);
      break;
    }
    for (int k = 1; k < length; ++k)
      code = (code << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3Fu);
    codes.push_back(code);
    i += static_cast<std::size_t>(length);
  }
  return codes;
}

}  // namespace

int text_length_px(std::string_view text, int scale) {
  const auto count = static_cast<int>(code_points(text).size());
  return count == 0 ? 0 : (count * kGlyphAdvance - 1) * scale;
}

void draw_text(Canvas& canvas, std::string_view text, int column, int row, int scale, Rgb colour,
               TextDirection direction) {
  int pen = 0;  // along the text, in font pixels
  for (char32_t code : code_points(text)) {
    const GlyphRows& rows = glyph(code);
    for (int gy = 0; gy < kGlyphHeight; ++gy)
      for (int gx = 0; gx < kGlyphWidth; ++gx) {
        if (!(rows[gy] & (1u << (kGlyphWidth - 1 - gx)))) continue;
        const int along = (pen + gx) * scale, across = gy * scale;
        for (int sy = 0; sy < scale; ++sy)
          for (int sx = 0; sx < scale; ++sx) {
            if (direction == TextDirection::horizontal)
              canvas.set(column + along + sx, row + across + sy, colour);
            else  // reading upwards: along the text is up the page, glyph tops face left
              canvas.set(column + across + sy, row - along - sx, colour);
          }
      }
    pen += kGlyphAdvance;
  }
}

}  // namespace fourpop
