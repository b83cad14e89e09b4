#pragma once
// The Wendland (1995) C2 kernel in 3D, written with the same convention as the cubic spline:
// `h` is HALF the support, W vanishes for r >= 2h, so the two kernels are interchangeable at the
// same h (Dehnen & Aly 2012, Table 1, with H = 2h).
#include <numbers>

namespace fourpop {

struct WendlandC2 {
  static constexpr const char* name = "wendland_c2";
  static constexpr double support = 2.0;
  // W(r, h) = norm / h³ · w(q) with w(q) = (1 − q/2)⁴ (1 + 2q), norm = 21/(16π).
  static constexpr double norm = 21.0 / (16.0 * std::numbers::pi);

  static constexpr double shape(double q) noexcept {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    const double t2 = t * t;
    return t2 * t2 * (1.0 + 2.0 * q);
  }

  // (dw/dq)/q = −5 (1 − q/2)³.
  static constexpr double shape_slope_over_q(double q) noexcept {
    if (q >= 2.0) return 0.0;
    const double t = 1.0 - 0.5 * q;
    return -5.0 * t * t * t;
  }
};

}  // namespace fourpop
