#include "report/figure.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace fourpop::client::report {
namespace {

constexpr const char* kFont = "DejaVu Sans";

struct Range {
  double lo = 0, hi = 1;
};

// The data range of one axis, in axis units (log10 for a log axis), widened a little so that no
// marker sits on the frame.
Range axis_range(const Figure& f, const Axis& axis, bool x) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Series& s : f.series)
    for (const Point& p : s.points) {
      const double v = x ? p.x : p.y;
      if (!std::isfinite(v) || (axis.log && v <= 0)) continue;
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  if (axis.min) lo = *axis.min;
  if (axis.max) hi = *axis.max;
  if (!(lo <= hi)) return {};
  if (axis.log) lo = std::log10(lo), hi = std::log10(hi);
  if (hi - lo < 1e-12) lo -= 0.5, hi += 0.5;
  const double pad = 0.04 * (hi - lo);
  if (!axis.min) lo -= pad;
  if (!axis.max) hi += pad;
  return {lo, hi};
}

// Tick values (in data units) for a linear axis: 1, 2 or 5 × 10^k apart, about five of them.
std::vector<double> linear_ticks(Range r) {
  const double raw = (r.hi - r.lo) / 5;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / decade < 1.5 ? decade : raw / decade < 3.5 ? 2 * decade : 5 * decade;
  std::vector<double> ticks;
  for (double t = std::ceil(r.lo / step) * step; t <= r.hi + 1e-9 * step; t += step)
    ticks.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return ticks;
}

std::string tick_label(double v, bool log) {
  char text[32];
  if (log) {
    const int e = int(std::lround(std::log10(v)));
    if (e >= -2 && e <= 3)
      std::snprintf(text, sizeof text, "%g", v);
    else
      std::snprintf(text, sizeof text, "1e%d", e);
  } else {
    std::snprintf(text, sizeof text, "%g", v);
  }
  return text;
}

void draw_marker(cairo_t* cr, double x, double y, Marker m, bool hollow, double size) {
  switch (m) {
    case Marker::circle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, size, 0, 2 * M_PI);
      break;
    case Marker::triangle:
      cairo_move_to(cr, x, y - 1.2 * size);
      cairo_line_to(cr, x + 1.1 * size, y + 0.8 * size);
      cairo_line_to(cr, x - 1.1 * size, y + 0.8 * size);
      cairo_close_path(cr);
      break;
    case Marker::square:
      cairo_rectangle(cr, x - 0.9 * size, y - 0.9 * size, 1.8 * size, 1.8 * size);
      break;
    case Marker::cross:
      cairo_move_to(cr, x - size, y - size);
      cairo_line_to(cr, x + size, y + size);
      cairo_move_to(cr, x - size, y + size);
      cairo_line_to(cr, x + size, y - size);
      cairo_set_line_width(cr, 2.0);
      cairo_stroke(cr);
      return;
  }
  if (hollow) {
    cairo_set_line_width(cr, 1.6);
    cairo_stroke(cr);
  } else {
    cairo_fill(cr);
  }
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// `text` in lines no wider than `room`, broken at spaces (a word wider than the room stands alone).
std::vector<std::string> wrapped(cairo_t* cr, const std::string& text, double room) {
  std::vector<std::string> lines;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    const std::string joined = line.empty() ? word : line + " " + word;
    if (!line.empty() && text_width(cr, joined) > room) {
      lines.push_back(line);
      line = word;
    } else {
      line = joined;
    }
    word.clear();
  };
  for (char c : text) {
    if (c == ' ')
      flush_word();
    else
      word += c;
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// One legend entry's text at (x, y), wrapped to `room`; returns the next entry's y.
double legend_text(cairo_t* cr, const std::string& text, double x, double y, double room) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  for (const std::string& line : wrapped(cr, text, room)) {
    cairo_move_to(cr, x, y);
    cairo_show_text(cr, line.c_str());
    y += 18;
  }
  return y + 4;
}

}  // namespace

bool spans_a_decade(double lowest, double highest) {
  return lowest > 0 && highest / lowest >= 10;
}

void write_png(const Figure& f, const std::string& path, int width, int height) {
  const Range xr = axis_range(f, f.x, true), yr = axis_range(f, f.y, false);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> context(cairo_create(surface.get()),
                                                             cairo_destroy);
  cairo_t* cr = context.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);

  // The plot area, leaving room for the title, the tick labels, the axis labels and the legend.
  const double left = 86, right = width - 250.0, top = 52, bottom = height - 66.0;
  auto px = [&](double v) {
    const double a = f.x.log ? std::log10(v) : v;
    return left + (a - xr.lo) / (xr.hi - xr.lo) * (right - left);
  };
  auto py = [&](double v) {
    const double a = f.y.log ? std::log10(v) : v;
    return bottom - (a - yr.lo) / (yr.hi - yr.lo) * (bottom - top);
  };
  auto drawable = [&](const Point& p) {
    return std::isfinite(p.x) && std::isfinite(p.y) && !(f.x.log && p.x <= 0) &&
           !(f.y.log && p.y <= 0);
  };

  // Title and frame.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_font_size(cr, 17);
  cairo_move_to(cr, left, 32);
  cairo_show_text(cr, f.title.c_str());
  cairo_set_line_width(cr, 1.2);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);

  // Ticks, labels and a light grid.
  cairo_set_font_size(cr, 12);
  auto ticks = [&](const Axis& axis, Range r) {
    std::vector<double> values;
    if (axis.log) {
      // Every decade, or every second, fifth, ... where there are more than eight.
      const double decades = std::floor(r.hi) - std::ceil(r.lo) + 1;
      const double step = decades <= 8 ? 1 : decades <= 16 ? 2 : decades <= 40 ? 5 : 10;
      for (double e = std::ceil(r.lo / step) * step; e <= r.hi + 1e-9; e += step)
        values.push_back(std::pow(10.0, e));
    } else
      values = linear_ticks(r);
    return values;
  };
  // A grid line from (x0, y0) to (x1, y1) and the tick's label at (lx, ly), right-aligned when
  // `right_aligned`, else centred.
  auto grid = [&](double x0, double y0, double x1, double y1, const std::string& label, double lx,
                  double ly, bool right_aligned) {
    cairo_set_source_rgb(cr, 0.88, 0.88, 0.88);
    cairo_move_to(cr, x0, y0), cairo_line_to(cr, x1, y1), cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    const double w = text_width(cr, label);
    cairo_move_to(cr, right_aligned ? lx - w : lx - w / 2, ly);
    cairo_show_text(cr, label.c_str());
  };
  for (double t : ticks(f.x, xr))
    grid(px(t), top, px(t), bottom, tick_label(t, f.x.log), px(t), bottom + 18, false);
  for (double t : ticks(f.y, yr))
    grid(left, py(t), right, py(t), tick_label(t, f.y.log), left - 8, py(t) + 4, true);
  cairo_set_font_size(cr, 14);
  cairo_move_to(cr, (left + right) / 2 - text_width(cr, f.x.label) / 2, height - 22.0);
  cairo_show_text(cr, f.x.label.c_str());
  cairo_save(cr);
  cairo_move_to(cr, 24, (top + bottom) / 2 + text_width(cr, f.y.label) / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, f.y.label.c_str());
  cairo_restore(cr);

  // The series, clipped to the plot area.
  std::size_t drawn = 0;
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  for (const Series& s : f.series) {
    cairo_set_source_rgb(cr, s.rgb[0], s.rgb[1], s.rgb[2]);
    if (s.line) {
      bool open = false;
      cairo_set_line_width(cr, 1.6);
      for (const Point& p : s.points) {
        if (!drawable(p)) {
          open = false;
          continue;
        }
        if (open)
          cairo_line_to(cr, px(p.x), py(p.y));
        else
          cairo_move_to(cr, px(p.x), py(p.y));
        open = true;
      }
      cairo_stroke(cr);
    }
    for (const Point& p : s.points)
      if (s.markers && drawable(p)) {
        // An open marker is also paler, so that a cross (always stroked) reads as open too.
        cairo_set_source_rgba(cr, s.rgb[0], s.rgb[1], s.rgb[2], p.hollow ? 0.5 : 1.0);
        draw_marker(cr, px(p.x), py(p.y), p.marker, p.hollow, 5);
        ++drawn;
      }
  }
  cairo_restore(cr);
  for (const Series& s : f.series)
    if (!s.markers)
      for (const Point& p : s.points) drawn += drawable(p);
  if (drawn == 0) throw std::runtime_error(path + ": no point of '" + f.title + "' to draw");

  // The legend: the series, then the marker shapes.
  cairo_set_font_size(cr, 13);
  double y = top + 14;
  const double lx = right + 18;
  const double room = width - (lx + 32) - 8;  // the legend's text width
  for (const Series& s : f.series) {
    cairo_set_source_rgb(cr, s.rgb[0], s.rgb[1], s.rgb[2]);
    cairo_set_line_width(cr, 2);
    cairo_move_to(cr, lx, y - 4), cairo_line_to(cr, lx + 24, y - 4), cairo_stroke(cr);
    y = legend_text(cr, s.name, lx + 32, y, room);
  }
  y += 8;
  for (const MarkerKey& k : f.markers) {
    cairo_set_source_rgba(cr, 0.2, 0.2, 0.2, k.hollow ? 0.5 : 1.0);
    draw_marker(cr, lx + 12, y - 4, k.marker, k.hollow, 5);
    y = legend_text(cr, k.label, lx + 32, y, room);
  }

  cairo_surface_flush(surface.get());
  if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write the figure " + path);
}

}  // namespace fourpop::client::report
