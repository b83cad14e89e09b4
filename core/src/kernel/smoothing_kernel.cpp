#include "fourpop/kernel/smoothing_kernel.hpp"

namespace fourpop {

double SmoothingKernel::support_factor() const noexcept {
  return with_kernel(type_, [](auto k) { return decltype(k)::support; });
}

double SmoothingKernel::value(double r, double h) const noexcept {
  return with_kernel(type_, [=](auto k) { return kernel_value<decltype(k)>(r, h); });
}

double SmoothingKernel::gradient_factor(double r, double h) const noexcept {
  return with_kernel(type_, [=](auto k) { return kernel_gradient_factor<decltype(k)>(r, h); });
}

double SmoothingKernel::radial_derivative(double r, double h) const noexcept {
  return r * gradient_factor(r, h);
}

}  // namespace fourpop
