#include "fourpop/sph/artificial_stress.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace fourpop {

namespace {

// (σ − a I)(σ − b I) = σ² − (a + b) σ + a b I: a polynomial in σ, so symmetric.
SymmetricTensor3 product_of_shifts(const SymmetricTensor3& s, double a, double b) {
  return (s.squared() - s * (a + b)).shifted(-a * b);
}

// The roots of the Chebyshev cubic 4c³ − 3c = r, |r| <= 1, largest first. The principal
// stresses are mean + 2p c_k with r = det(σ − mean I)/(2p³) (Smith 1961), and the roots are
// cos((acos r + 2πk)/3); here they are found without acos and cos. The root of largest magnitude
// (in [√3/2, 1] for r >= 0, its mirror for r < 0) is simple, f' = 12c² − 3 >= 6 there, so Newton's
// method from a cubic fit (interpolating at the four Chebyshev nodes of [0, 1]) converges
// quadratically: 4.1e-5 → 2.9e-9 → round-off (1.1e-16) in two steps, checked at 20,001 points. The
// other two solve c² + c c_1 + c_1² − 3/4 = 0 (the roots sum to 0 and their pairwise products to
// −3/4); they merge where r → ±1, as every closed form's do.
std::array<double, 3> chebyshev_roots(double r) {
  const double a = std::abs(r);
  double c = 0.8660663295331918 +
             a * (0.16533035022084586 + a * (-0.04069119742288955 + a * 0.009319683897483354));
  for (int k = 0; k < 2; ++k) c -= (c * (4 * c * c - 3) - a) / (12 * c * c - 3);
  const double spread = std::sqrt(std::max(0.0, 3 * (1 - c) * (1 + c)));
  if (r >= 0) return {c, 0.5 * (spread - c), -0.5 * (spread + c)};
  return {0.5 * (spread + c), 0.5 * (c - spread), -c};
}

}  // namespace

// R = Σ_a R_a P_a over the principal stresses σ_a > 0, with the spectral projectors
// P_a = Π_{b≠a} (σ − σ_b I)/(σ_a − σ_b), so no eigenvectors are needed. The eigenvalues are the
// roots of the characteristic cubic (chebyshev_roots above). Where one principal stress
// is tensile, R = R_1 P_1; where two are, R = −(ε/ρ²)(σ − σ_3 P_3); where all are, R = −(ε/ρ²) σ.
// Each projector is weighted by a principal stress no larger than its denominators' gaps
// (σ_1 ≤ σ_1 − σ_2 when σ_2 ≤ 0, and likewise for P_3), so near-equal principal stresses cost
// no accuracy: R is exact to round-off of |σ| ε/ρ².
SymmetricTensor3 artificial_stress(const SymmetricTensor3& s, double density, double epsilon) {
  // No principal stress is positive when every Gershgorin disc lies in (−∞, 0]: R = 0 exactly,
  // without solving the cubic (compressed dust).
  if (s.xx + std::abs(s.xy) + std::abs(s.xz) <= 0 && s.yy + std::abs(s.xy) + std::abs(s.yz) <= 0 &&
      s.zz + std::abs(s.xz) + std::abs(s.yz) <= 0)
    return {};
  const double scale = -epsilon / (density * density);
  // Sylvester's criterion on the leading minors xx, xx yy − xy², det σ: alternating in sign, σ is
  // negative definite (R = 0); all positive, positive definite (R = −(ε/ρ²) σ). The margins,
  // 10⁻¹⁰ of the matching power of M = max |σ_ab|, lie far above the minors' rounding (~10⁻¹⁵),
  // so a state they pass has every |σ_a| >= |det|/(3M)² > 10⁻¹¹ M: the cubic would give the same
  // R bit for bit.
  const double m = std::max({std::abs(s.xx), std::abs(s.yy), std::abs(s.zz), std::abs(s.xy),
                             std::abs(s.xz), std::abs(s.yz)});
  const double minor2 = s.xx * s.yy - s.xy * s.xy;
  const double det = s.determinant();
  const double margin2 = 1e-10 * m * m, margin3 = margin2 * m;
  if (minor2 > margin2) {
    if (s.xx < 0 && det < -margin3) return {};
    if (s.xx > 0 && det > margin3) return s * scale;
  }
  const double mean = s.trace() / 3;
  const SymmetricTensor3 deviator = s.shifted(mean);
  const double p2 = deviator.contract(deviator) / 6;
  if (!(p2 > 0)) return mean > 0 ? SymmetricTensor3::identity(scale * mean) : SymmetricTensor3{};
  const double p = std::sqrt(p2);
  // det(σ − mean I) / (2 p³), in [−1, 1] up to round-off.
  const double r = std::clamp(deviator.determinant() / (2 * p2 * p), -1.0, 1.0);
  const std::array<double, 3> c = chebyshev_roots(r);
  const double s1 = mean + 2 * p * c[0];  // σ_1 ≥ σ_2 ≥ σ_3
  const double s3 = mean + 2 * p * c[2];
  const double s2 = 3 * mean - s1 - s3;
  if (!(s1 > 0)) return {};
  if (s3 > 0) return s * scale;
  if (!(s2 > 0)) {
    const double weight = scale * s1 / ((s1 - s2) * (s1 - s3));
    return product_of_shifts(s, s2, s3) * weight;
  }
  const double weight = s3 / ((s3 - s1) * (s3 - s2));
  return (s - product_of_shifts(s, s1, s2) * weight) * scale;
}

}  // namespace fourpop
