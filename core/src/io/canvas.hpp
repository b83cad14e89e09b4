#pragma once
// A plain RGB raster for the figures of render.cpp (private to core/src/io).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "fourpop/io/render.hpp"

namespace fourpop {

class Canvas {
 public:
  Canvas(int width_px, int height_px, Rgb fill)
      : width_(width_px),
        height_(height_px),
        rgb_(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 3) {
    for (std::size_t p = 0; p < rgb_.size(); p += 3) std::copy(fill.begin(), fill.end(), &rgb_[p]);
  }
  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

  // Pixels outside the canvas are ignored, so callers can draw partly visible shapes.
  void set(int column, int row, Rgb colour) {
    if (column < 0 || row < 0 || column >= width_ || row >= height_) return;
    std::copy(colour.begin(), colour.end(), &rgb_[offset(column, row)]);
  }
  Rgb get(int column, int row) const {
    const std::size_t p = offset(column, row);
    return {rgb_[p], rgb_[p + 1], rgb_[p + 2]};
  }
  // Columns [left, right) × rows [top, bottom).
  void fill_rect(int left, int top, int right, int bottom, Rgb colour) {
    for (int row = std::max(top, 0); row < std::min(bottom, height_); ++row)
      for (int column = std::max(left, 0); column < std::min(right, width_); ++column)
        set(column, row, colour);
  }
  // A one-pixel-wide rectangle outline around [left, right) × [top, bottom).
  void frame_rect(int left, int top, int right, int bottom, Rgb colour) {
    fill_rect(left, top, right, top + 1, colour);
    fill_rect(left, bottom - 1, right, bottom, colour);
    fill_rect(left, top, left + 1, bottom, colour);
    fill_rect(right - 1, top, right, bottom, colour);
  }

 private:
  std::size_t offset(int column, int row) const {
    return (static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
            static_cast<std::size_t>(column)) *
           3;
  }
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

}  // namespace fourpop
