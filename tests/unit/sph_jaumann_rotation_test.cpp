// docs/model.md §2 and §9: a stress carried by a rigid rotation co-rotates exactly, through the
// stress-rate function and through the SPH velocity gradient that feeds it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "fourpop/material/sirono_porosity.hpp"
#include "fourpop/scenario/collision_bodies.hpp"
#include "fourpop/sph/deviatoric_stress.hpp"
#include "support/brute_force_neighbours.hpp"
#include "support/reference_sph_rates.hpp"

namespace fourpop {
namespace {

using testing::brute_force_neighbours;

Eigen::Matrix3d full(const SymmetricTensor3& s) {
  Eigen::Matrix3d m;
  m << s.xx, s.xy, s.xz, s.xy, s.yy, s.yz, s.xz, s.yz, s.zz;
  return m;
}

// Integrates dS/dt = jaumann_stress_rate(∇v, S, μ) with classical RK4.
SymmetricTensor3 integrate(const Tensor3& g, SymmetricTensor3 s, double duration, int steps) {
  const double dt = duration / steps;
  auto add = [](const SymmetricTensor3& a, const SymmetricTensor3& b, double f) {
    return SymmetricTensor3::deviator(a.xx + f * b.xx, a.yy + f * b.yy, a.xy + f * b.xy,
                                      a.xz + f * b.xz, a.yz + f * b.yz);
  };
  for (int k = 0; k < steps; ++k) {
    const SymmetricTensor3 k1 = jaumann_stress_rate(g, s, 1e5);
    const SymmetricTensor3 k2 = jaumann_stress_rate(g, add(s, k1, dt / 2), 1e5);
    const SymmetricTensor3 k3 = jaumann_stress_rate(g, add(s, k2, dt / 2), 1e5);
    const SymmetricTensor3 k4 = jaumann_stress_rate(g, add(s, k3, dt), 1e5);
    s = SymmetricTensor3::deviator(s.xx + dt / 6 * (k1.xx + 2 * k2.xx + 2 * k3.xx + k4.xx),
                                   s.yy + dt / 6 * (k1.yy + 2 * k2.yy + 2 * k3.yy + k4.yy),
                                   s.xy + dt / 6 * (k1.xy + 2 * k2.xy + 2 * k3.xy + k4.xy),
                                   s.xz + dt / 6 * (k1.xz + 2 * k2.xz + 2 * k3.xz + k4.xz),
                                   s.yz + dt / 6 * (k1.yz + 2 * k2.yz + 2 * k3.yz + k4.yz));
  }
  return s;
}

// ∇v of v = ω × r: ∂v_a/∂x_b = ε_acb ω_c.
Tensor3 rigid_rotation(const Eigen::Vector3d& w) {
  Tensor3 g;
  g.t[0][1] = -w.z(), g.t[0][2] = w.y();
  g.t[1][0] = w.z(), g.t[1][2] = -w.x();
  g.t[2][0] = -w.y(), g.t[2][1] = w.x();
  return g;
}

// S(t) = Q(t) S0 Q(t)ᵀ with Q the rotation by |ω| t about ω. RK4 with 2000 steps over a third
// of a turn has a truncation error ~ (ω dt)⁴ ~ 1e-13 relative; 1e-10 of |S0| is round-off room.
// A wrong sign of the rotation term rotates S the other way: an O(1) error.
TEST(Jaumann, StressCoRotatesWithRigidRotation) {
  const Eigen::Vector3d w(0.3, -0.5, 0.8);
  const SymmetricTensor3 s0 = SymmetricTensor3::deviator(120.0, -40.0, 35.0, -15.0, 60.0);
  const double t = (2 * M_PI / w.norm()) / 3;
  const SymmetricTensor3 s = integrate(rigid_rotation(w), s0, t, 2000);
  const Eigen::Matrix3d q = Eigen::AngleAxisd(w.norm() * t, w.normalized()).toRotationMatrix();
  const Eigen::Matrix3d expected = q * full(s0) * q.transpose();
  EXPECT_LT((full(s) - expected).norm(), 1e-10 * full(s0).norm());
  // Invariants of a co-rotated tensor are unchanged.
  EXPECT_NEAR(second_invariant(s), second_invariant(s0), 1e-9 * second_invariant(s0));
  EXPECT_NEAR(full(s).determinant(), full(s0).determinant(),
              1e-9 * std::abs(full(s0).determinant()));
}

TEST(Jaumann, HookeanPartIsTracelessDeviatoricStrainRate) {
  Tensor3 g;  // uniaxial compression rate along x
  g.t[0][0] = -2.0;
  const SymmetricTensor3 ds = jaumann_stress_rate(g, {}, 1000.0);
  // 2μ(ε̇ − tr/3): xx = 2000 (−2 + 2/3), yy = zz = 2000 (2/3).
  EXPECT_DOUBLE_EQ(ds.xx, 2000.0 * (-2.0 + 2.0 / 3.0));
  EXPECT_DOUBLE_EQ(ds.yy, 2000.0 * (2.0 / 3.0));
  EXPECT_NEAR(ds.zz, 2000.0 * (2.0 / 3.0), 1e-9);
}

TEST(VonMises, FactorUsesHalfSSAsJ2) {
  const SymmetricTensor3 s =
      SymmetricTensor3::deviator(100, -100, 0, 0, 0);  // S:S = 2·100², J2 = 10⁴
  EXPECT_DOUBLE_EQ(second_invariant(s), 1e4);
  // sqrt(3 J2) = 173.2 > Y = 150: the radial return scales S onto the yield surface,
  // the paper's squared factor by the square of that.
  EXPECT_DOUBLE_EQ(von_mises_factor(1e4, 150.0), std::sqrt(150.0 * 150.0 / 3e4));
  EXPECT_DOUBLE_EQ(von_mises_factor(1e4, 150.0, false), 150.0 * 150.0 / 3e4);
  EXPECT_DOUBLE_EQ(von_mises_factor(1e4, 1000.0), 1.0);
  EXPECT_DOUBLE_EQ(von_mises_factor(1e4, std::numeric_limits<double>::infinity()), 1.0);
}

// docs/model.md §3: an increment that carries sqrt(3 J2) to 2Y ends on the yield surface with the
// radial return, at Y/2 with the squared factor (which is why that one needs tiny steps).
TEST(VonMises, RadialReturnLandsOnTheYieldSurfaceAtAnyOvershoot) {
  const double y = 735.0;  // Y(0.35), Pa
  for (double overshoot : {1.001, 1.5, 2.0, 10.0}) {
    const double scale = overshoot * y / std::sqrt(3.0);  // sqrt(3 J2) = overshoot · Y
    SymmetricTensor3 s = SymmetricTensor3::deviator(scale, -scale, 0, 0, 0);
    s.xx /= std::sqrt(3.0 * second_invariant(s)) / (overshoot * y);
    s.yy = -s.xx;
    const double j2 = second_invariant(s);
    ASSERT_NEAR(std::sqrt(3.0 * j2), overshoot * y, 1e-9 * y);
    const double radial = von_mises_factor(j2, y) * std::sqrt(3.0 * j2);
    const double squared = von_mises_factor(j2, y, false) * std::sqrt(3.0 * j2);
    EXPECT_NEAR(radial, y, 1e-12 * y) << overshoot;
    EXPECT_NEAR(squared, y / overshoot, 1e-12 * y) << overshoot;
  }
}

// The SPH velocity gradient of a rigidly rotating lattice ball, at interior particles, is the
// rotation's ∇v (transposition would flip the sign of the rotation term) up to the lattice
// quadrature error of the kernel gradient (1.8e-2 at h = 1.2 Δx, kernel_normalisation_test):
// tolerance 2.5e-2 |ω|, while a transposed gradient is off by 2|ω| in some component.
TEST(Jaumann, SphVelocityGradientOfRigidRotation) {
  const MaterialParameters m = material_preset(kDefaultMaterialPreset);
  ParticleSet p;
  const double dx = 0.002;
  const Eigen::Vector3d w(2.0, -1.0, 3.0);
  append_body(p, lattice_sphere(0.02, dx, {0.5, 0.5, 0.5}), {0, 0, 0}, {0, 0, 0},
              {w.x(), w.y(), w.z()}, 0.35, dx, 1.2 * dx, BodyId::target, m);
  NeighbourList list = brute_force_neighbours(p.x, p.y, p.z, p.smoothing_length, 2.0);
  SphOptions options;
  testing::ReferenceSphScratch work;
  SphRates rates;
  testing::reference_solid_body_rates(p, m, list, 2.0, options, {}, work, rates);
  const Tensor3 exact = rigid_rotation(w);
  int interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (std::hypot(p.x[i], p.y[i], p.z[i]) > 0.02 - 2.5 * dx) continue;
    ++interior;
    const auto& g = work.velocity_gradient[i].t;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) ASSERT_NEAR(g[a][b], exact.t[a][b], 2.5e-2 * w.norm()) << a << b;
    EXPECT_NEAR(rates.density_rate[i], 0.0, 1e-12 * w.norm() * p.density[i]);
  }
  EXPECT_GT(interior, 500);
}

}  // namespace
}  // namespace fourpop
