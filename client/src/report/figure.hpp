#pragma once
// A chart drawn with Cairo (text through fontconfig and FreeType, in DejaVu Sans): axes with
// linear or decade ticks, series of markers joined by lines, a legend of the series and of the
// marker shapes. What `fourpop report` draws its figures with (client/src/report/report.hpp).
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace fourpop::client::report {

enum class Marker { circle, triangle, square, cross };

struct Point {
  double x = 0, y = 0;
  Marker marker = Marker::circle;
  bool hollow = false;  // drawn as an outline (e.g. an outcome that did not settle)
};

struct Series {
  std::string name;
  std::array<double, 3> rgb{0, 0, 0};  // 0–1
  bool line = true;                    // join the points, in the order given
  bool markers = true;                 // draw a marker at each point
  std::vector<Point> points;
};

struct Axis {
  std::string label;
  bool log = false;                // decades; points at or below 0 are not drawn
  std::optional<double> min, max;  // unset: the data's range
};

// A marker shape named in the legend ("● sticking").
struct MarkerKey {
  Marker marker = Marker::circle;
  bool hollow = false;
  std::string label;
};

struct Figure {
  std::string title;
  Axis x, y;
  std::vector<Series> series;
  std::vector<MarkerKey> markers;
};

// Whether an axis over [lowest, highest] positive values should be logarithmic: a decade or more.
bool spans_a_decade(double lowest, double highest);

// Writes `figure` as a width × height PNG. Throws std::runtime_error naming the path when Cairo
// cannot write it, or when no point can be drawn.
void write_png(const Figure& figure, const std::string& path, int width = 960, int height = 640);

}  // namespace fourpop::client::report
