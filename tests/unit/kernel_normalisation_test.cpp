// docs/model.md §9: the kernel integrates to one and its gradient is antisymmetric.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "fourpop/kernel/smoothing_kernel.hpp"

namespace fourpop {
namespace {

class KernelTest : public ::testing::TestWithParam<KernelType> {};

// ∫ W dV = 4π ∫₀^{2h} r² W(r) dr by composite Simpson on 20,000 intervals. Both kernels are
// piecewise polynomials with breaks at q = 1 (cubic) or none (Wendland) that fall on interval
// edges, so Simpson is exact up to round-off on each piece: 1e-12 is round-off, not truncation.
TEST_P(KernelTest, RadialQuadratureIsOne) {
  const SmoothingKernel kernel(GetParam());
  const double h = 0.0031;
  const int intervals = 20000;
  const double b = kernel.support_factor() * h;
  const double dr = b / intervals;
  double sum = 0;
  for (int k = 0; k <= intervals; ++k) {
    const double r = k * dr;
    const double weight = (k == 0 || k == intervals) ? 1 : (k % 2 ? 4 : 2);
    sum += weight * 4 * std::numbers::pi * r * r * kernel.value(r, h);
  }
  EXPECT_NEAR(sum * dr / 3, 1.0, 1e-12);
}

// Σ_j Δx³ W(r_ij) on a cubic lattice. The lattice sum is a quadrature whose error (Poisson
// summation: the kernel's transform at the reciprocal lattice vectors) falls as more neighbours
// are covered. Measured: at the default h = 1.2 Δx, 8e-4 (M4) and 1.7e-2 (Wendland C2, which
// needs more neighbours, Dehnen & Aly 2012); at h = 2 Δx, 8e-5 and 5e-4. Tolerances: 2.5e-2 at
// 1.2 Δx, 2e-3 at 2 Δx; a wrong normalisation constant fails both by far.
double lattice_sum(const SmoothingKernel& kernel, double eta) {
  const double dx = 0.0026, h = eta * dx;
  double sum = 0;
  for (int i = -6; i <= 6; ++i)
    for (int j = -6; j <= 6; ++j)
      for (int k = -6; k <= 6; ++k)
        sum += dx * dx * dx * kernel.value(dx * std::sqrt(double(i * i + j * j + k * k)), h);
  return sum;
}

TEST_P(KernelTest, LatticeSumConvergesToOne) {
  const SmoothingKernel kernel(GetParam());
  EXPECT_NEAR(lattice_sum(kernel, 1.2), 1.0, 2.5e-2);
  EXPECT_NEAR(lattice_sum(kernel, 2.0), 1.0, 2e-3);
}

// The gradient factor is the derivative of W: central differences agree to their O(δ²)
// truncation (δ = 1e-6 h gives ~1e-10 relative; 1e-7 leaves room for cancellation).
TEST_P(KernelTest, GradientIsDerivativeOfValue) {
  const SmoothingKernel kernel(GetParam());
  const double h = 0.002;
  for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
    const double r = q * h, d = 1e-6 * h;
    const double numeric = (kernel.value(r + d, h) - kernel.value(r - d, h)) / (2 * d);
    EXPECT_NEAR(kernel.radial_derivative(r, h), numeric, 1e-7 * std::abs(numeric)) << q;
  }
  EXPECT_EQ(kernel.value(2 * h, h), 0.0);
  EXPECT_EQ(kernel.gradient_factor(2 * h, h), 0.0);
}

// ∇_i W_ij = (x_i − x_j) F(r_ij) with F even in the separation: swapping i and j flips the
// sign bit for bit, which is what makes the momentum equation conserve momentum to round-off.
TEST_P(KernelTest, GradientIsAntisymmetricBitForBit) {
  const SmoothingKernel kernel(GetParam());
  const double xi[3] = {0.0011, -0.0003, 0.0021}, xj[3] = {-0.0007, 0.0009, 0.0004};
  const double h = 0.0025;
  double dij[3], dji[3];
  for (int a = 0; a < 3; ++a) dij[a] = xi[a] - xj[a], dji[a] = xj[a] - xi[a];
  const double rij = std::sqrt(dij[0] * dij[0] + dij[1] * dij[1] + dij[2] * dij[2]);
  const double rji = std::sqrt(dji[0] * dji[0] + dji[1] * dji[1] + dji[2] * dji[2]);
  for (int a = 0; a < 3; ++a)
    EXPECT_EQ(dij[a] * kernel.gradient_factor(rij, h), -(dji[a] * kernel.gradient_factor(rji, h)));
  EXPECT_LT(kernel.gradient_factor(rij, h), 0.0);  // W decreases outwards
}

// The SPH gradient of a linear field on an interior lattice point: Σ_j Δx³ (x_j − x_i)_a ∂_b W
// = δ_ab up to the lattice-quadrature error (measured 1.8e-2 for M4 and 1.5e-2 for Wendland at
// h = 1.2 Δx; tolerance 2.5e-2), with no off-diagonal part and Σ_j ∇W = 0 exactly by the
// lattice's point symmetry (round-off).
TEST_P(KernelTest, LatticeGradientReproducesLinearField) {
  const SmoothingKernel kernel(GetParam());
  const double dx = 0.0026, h = 1.2 * dx;
  double m[3][3] = {};
  double g[3] = {};
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j)
      for (int k = -3; k <= 3; ++k) {
        const double d[3] = {-i * dx, -j * dx, -k * dx};  // x_i − x_j with x_i at the origin
        const double f =
            kernel.gradient_factor(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), h);
        for (int a = 0; a < 3; ++a) {
          g[a] += dx * dx * dx * d[a] * f;
          for (int b = 0; b < 3; ++b) m[a][b] += dx * dx * dx * (-d[a]) * d[b] * f;
        }
      }
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(g[a], 0.0, 1e-9);
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(m[a][b], a == b ? 1.0 : 0.0, a == b ? 2.5e-2 : 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, KernelTest,
                         ::testing::Values(KernelType::cubic_spline, KernelType::wendland_c2),
                         [](const auto& info) { return std::string(kernel_name(info.param)); });

TEST(Kernel, CubicSplineNormalisationIsOneOverPiHCubed) {
  // docs/model.md §4: W(0, h) = 1/(π h³) for M4.
  const double h = 0.01;
  EXPECT_DOUBLE_EQ(SmoothingKernel(KernelType::cubic_spline).value(0, h),
                   1.0 / (std::numbers::pi * h * h * h));
}

}  // namespace
}  // namespace fourpop
