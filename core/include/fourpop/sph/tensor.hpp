#pragma once
// The 3×3 tensors of the SPH core (docs/model.md §2, §4): one general tensor, for the velocity
// gradient, and one symmetric tensor, for the stress σ, the deviator S, the artificial stress R
// and the kernel-gradient moment B. Both are fixed-size aggregates of doubles, so the hot loops
// read their components by name and an array of them has the layout of the loops' gathered
// records; the few operations the core uses are here, written out once, each in the order of
// its formula (so a caller's results do not depend on which of them it calls). Eigen appears
// only inside the eigen-decomposition of the artificial stress
// (core/src/sph/artificial_stress.cpp).
namespace fourpop {

struct SymmetricTensor3;

// A general tensor, t[a][b]. The velocity gradient is stored as t[a][b] = ∂v_a/∂x_b.
struct Tensor3 {
  double t[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  constexpr double trace() const noexcept { return t[0][0] + t[1][1] + t[2][2]; }
  constexpr Tensor3& operator+=(const Tensor3& o) noexcept {
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) t[a][b] += o.t[a][b];
    return *this;
  }
  constexpr Tensor3 operator+(const Tensor3& o) const noexcept {
    Tensor3 sum = *this;
    return sum += o;
  }
  // ½(t + tᵀ), the strain rate ε̇ of a velocity gradient.
  constexpr SymmetricTensor3 symmetric_part() const noexcept;
  // ½(t − tᵀ), the spin Ω of a velocity gradient.
  constexpr Tensor3 antisymmetric_part() const noexcept {
    Tensor3 w;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) w.t[a][b] = 0.5 * (t[a][b] - t[b][a]);
    return w;
  }
  // The axial vector of t − tᵀ, (t_zy − t_yz, t_xz − t_zx, t_yx − t_xy): ∇×v for a velocity
  // gradient; returned through its components' squared norm where only |∇×v| is needed.
  constexpr double curl_squared() const noexcept {
    const double cx = t[2][1] - t[1][2], cy = t[0][2] - t[2][0], cz = t[1][0] - t[0][1];
    return cx * cx + cy * cy + cz * cz;
  }
};

// A symmetric tensor by its upper triangle.
struct SymmetricTensor3 {
  double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
  static constexpr SymmetricTensor3 identity(double f = 1.0) noexcept { return {f, f, f, 0, 0, 0}; }
  // The deviator from the five components the particle set stores: S_zz = −S_xx − S_yy.
  static constexpr SymmetricTensor3 deviator(double xx, double yy, double xy, double xz,
                                             double yz) noexcept {
    return {xx, yy, -xx - yy, xy, xz, yz};
  }
  // σ = −p I + S (docs/model.md §2).
  static constexpr SymmetricTensor3 stress(double pressure, const SymmetricTensor3& s) noexcept {
    return s.shifted(pressure);
  }
  // Component a, b (0 = x, 1 = y, 2 = z).
  constexpr double operator()(int a, int b) const noexcept {
    const int lo = a < b ? a : b, hi = a < b ? b : a;
    return lo == hi ? (lo == 0 ? xx : lo == 1 ? yy : zz) : (lo == 0 ? (hi == 1 ? xy : xz) : yz);
  }
  constexpr double trace() const noexcept { return xx + yy + zz; }
  // s − a I.
  constexpr SymmetricTensor3 shifted(double a) const noexcept {
    return {xx - a, yy - a, zz - a, xy, xz, yz};
  }
  constexpr SymmetricTensor3 operator*(double f) const noexcept {
    return {xx * f, yy * f, zz * f, xy * f, xz * f, yz * f};
  }
  constexpr SymmetricTensor3 operator+(const SymmetricTensor3& o) const noexcept {
    return {xx + o.xx, yy + o.yy, zz + o.zz, xy + o.xy, xz + o.xz, yz + o.yz};
  }
  constexpr SymmetricTensor3 operator-(const SymmetricTensor3& o) const noexcept {
    return {xx - o.xx, yy - o.yy, zz - o.zz, xy - o.xy, xz - o.xz, yz - o.yz};
  }
  constexpr SymmetricTensor3& operator+=(const SymmetricTensor3& o) noexcept {
    xx += o.xx, yy += o.yy, zz += o.zz, xy += o.xy, xz += o.xz, yz += o.yz;
    return *this;
  }
  // s s (a polynomial in s, so symmetric).
  constexpr SymmetricTensor3 squared() const noexcept {
    return {xx * xx + xy * xy + xz * xz, xy * xy + yy * yy + yz * yz, xz * xz + yz * yz + zz * zz,
            xx * xy + xy * yy + xz * yz, xx * xz + xy * yz + xz * zz, xy * xz + yy * yz + yz * zz};
  }
  // s : o = Σ_ab s_ab o_ab.
  constexpr double contract(const SymmetricTensor3& o) const noexcept {
    return (xx * o.xx + yy * o.yy + zz * o.zz) + 2 * (xy * o.xy + xz * o.xz + yz * o.yz);
  }
  // det s, by cofactors along the first row.
  constexpr double determinant() const noexcept {
    return xx * (yy * zz - yz * yz) - xy * (xy * zz - yz * xz) + xz * (xy * yz - yy * xz);
  }
  // adj s = det(s) s⁻¹, symmetric for a symmetric s.
  constexpr SymmetricTensor3 adjugate() const noexcept {
    return {yy * zz - yz * yz, xx * zz - xz * xz, xx * yy - xy * xy,
            xz * yz - xy * zz, xy * yz - xz * yy, xy * xz - xx * yz};
  }
};

constexpr SymmetricTensor3 Tensor3::symmetric_part() const noexcept {
  return {t[0][0],
          t[1][1],
          t[2][2],
          0.5 * (t[0][1] + t[1][0]),
          0.5 * (t[0][2] + t[2][0]),
          0.5 * (t[1][2] + t[2][1])};
}

// g s, (g s)[a][b] = Σ_c g[a][c] s[c][b].
constexpr Tensor3 operator*(const Tensor3& g, const SymmetricTensor3& s) noexcept {
  Tensor3 out;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      out.t[a][b] = g.t[a][0] * s(0, b) + g.t[a][1] * s(1, b) + g.t[a][2] * s(2, b);
  return out;
}

// s o, (s o)[a][b] = Σ_c s[a][c] o[c][b]: general, unless s and o commute.
constexpr Tensor3 operator*(const SymmetricTensor3& s, const SymmetricTensor3& o) noexcept {
  Tensor3 out;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      out.t[a][b] = s(a, 0) * o(0, b) + s(a, 1) * o(1, b) + s(a, 2) * o(2, b);
  return out;
}

// m + mᵀ, symmetric.
constexpr SymmetricTensor3 symmetrised(const Tensor3& m) noexcept {
  return {2 * m.t[0][0],         2 * m.t[1][1],         2 * m.t[2][2],
          m.t[0][1] + m.t[1][0], m.t[0][2] + m.t[2][0], m.t[1][2] + m.t[2][1]};
}

}  // namespace fourpop
