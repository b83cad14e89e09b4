#pragma once
// The cubic B-spline M4 kernel (Monaghan & Lattanzio 1985), docs/model.md §4. `h` is the smoothing
// length, HALF the support: W vanishes for r >= 2h.
#include <numbers>

namespace fourpop {

struct CubicSpline {
  static constexpr const char* name = "cubic_spline";
  // Support radius in units of h.
  static constexpr double support = 2.0;
  // 3D normalisation: W(r, h) = norm / h³ · w(r/h), norm = 1/π.
  static constexpr double norm = 1.0 / std::numbers::pi;

  // Dimensionless shape w(q), q = r/h.
  static constexpr double shape(double q) noexcept {
    if (q < 1.0) return 1.0 - 1.5 * q * q + 0.75 * q * q * q;
    if (q < 2.0) {
      const double t = 2.0 - q;
      return 0.25 * t * t * t;
    }
    return 0.0;
  }

  // (dw/dq)/q: finite at q = 0, so the gradient needs no division by r.
  static constexpr double shape_slope_over_q(double q) noexcept {
    if (q < 1.0) return -3.0 + 2.25 * q;
    if (q < 2.0) {
      const double t = 2.0 - q;
      return -0.75 * t * t / q;
    }
    return 0.0;
  }
};

}  // namespace fourpop
