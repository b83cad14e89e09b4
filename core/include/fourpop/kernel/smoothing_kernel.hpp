#pragma once
// The kernel of a run is chosen by numerics.kernel (docs/model.md §4). Hot loops are templates over
// the kernel type and are instantiated once per kernel; `with_kernel` makes the run-time choice
// once per loop, so a pair evaluation is never a virtual call. `SmoothingKernel` is the
// run-time interface for everything that is not a hot loop (tests, set-up, diagnostics).
//
// Convention everywhere: `h` is the smoothing length, HALF the kernel support (support = 2h).
#include <utility>

#include "fourpop/kernel/cubic_spline.hpp"
#include "fourpop/kernel/wendland_c2.hpp"
#include "fourpop/scenario/collision_spec.hpp"

namespace fourpop {

// Calls f(CubicSpline{}) or f(WendlandC2{}) according to `type`.
template <class F>
decltype(auto) with_kernel(KernelType type, F&& f) {
  switch (type) {
    case KernelType::wendland_c2:
      return std::forward<F>(f)(WendlandC2{});
    case KernelType::cubic_spline:
      break;
  }
  return std::forward<F>(f)(CubicSpline{});
}

// W(r, h) and its gradient for a kernel type K.
template <class K>
constexpr double kernel_value(double r, double h) noexcept {
  const double inv_h = 1.0 / h;
  return K::norm * inv_h * inv_h * inv_h * K::shape(r * inv_h);
}

// (dW/dr)/r, so that ∇_i W_ij = (x_i − x_j) · kernel_gradient_factor(r_ij, h).
template <class K>
constexpr double kernel_gradient_factor(double r, double h) noexcept {
  const double inv_h = 1.0 / h;
  const double inv_h2 = inv_h * inv_h;
  return K::norm * inv_h2 * inv_h2 * inv_h * K::shape_slope_over_q(r * inv_h);
}

class SmoothingKernel {
 public:
  explicit SmoothingKernel(KernelType type) : type_(type) {}
  KernelType type() const noexcept { return type_; }
  const char* name() const noexcept { return kernel_name(type_); }
  // Support radius in units of h (2 for both kernels).
  double support_factor() const noexcept;
  double value(double r, double h) const noexcept;
  // (dW/dr)/r (1/m⁵).
  double gradient_factor(double r, double h) const noexcept;
  // dW/dr (1/m⁴).
  double radial_derivative(double r, double h) const noexcept;

 private:
  KernelType type_;
};

}  // namespace fourpop
