#include "fourpop/sph/kernel_gradient_correction.hpp"

#include <algorithm>

#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/sph/pair_terms.hpp"

namespace fourpop {

SymmetricTensor3 kernel_gradient_correction(const SymmetricTensor3& b) noexcept {
  // The adjugate of a symmetric matrix is symmetric: six cofactors.
  const double cxx = b.yy * b.zz - b.yz * b.yz;
  const double cyy = b.xx * b.zz - b.xz * b.xz;
  const double czz = b.xx * b.yy - b.xy * b.xy;
  const double cxy = b.xz * b.yz - b.xy * b.zz;
  const double cxz = b.xy * b.yz - b.xz * b.yy;
  const double cyz = b.xy * b.xz - b.xx * b.yz;
  const double det = b.xx * cxx + b.xy * cxy + b.xz * cxz;
  if (!(det >= kMinMomentDeterminant)) return {1, 1, 1, 0, 0, 0};
  const double inv = 1.0 / det;
  return {cxx * inv, cyy * inv, czz * inv, cxy * inv, cxz * inv, cyz * inv};
}

Tensor3 corrected_velocity_gradient(const Tensor3& g, const SymmetricTensor3& l) noexcept {
  const double m[3][3] = {{l.xx, l.xy, l.xz}, {l.xy, l.yy, l.yz}, {l.xz, l.yz, l.zz}};
  Tensor3 out;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      out.t[a][b] = g.t[a][0] * m[0][b] + g.t[a][1] * m[1][b] + g.t[a][2] * m[2][b];
  return out;
}

namespace {

template <class K>
void corrections(const ParticleSet& p, const NeighbourList& list, double half_support,
                 int threads, std::vector<SymmetricTensor3>& out) {
  const std::size_t n = p.size();
  out.resize(n);
#pragma omp parallel for schedule(dynamic, 256) num_threads(std::max(threads, 1))
  for (std::size_t i = 0; i < n; ++i) {
    double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
    for (std::uint64_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::uint32_t j = list.neighbours[k];
      const PairVector d{p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      const PairKernel kernel = pair_kernel<K>(pair_dot(d, d), p.smoothing_length[i],
                                               p.smoothing_length[j], half_support);
      const SymmetricTensor3 m = kernel_moment_term(p.mass[j] / p.density[j], kernel.gradient, d);
      xx += m.xx, yy += m.yy, zz += m.zz, xy += m.xy, xz += m.xz, yz += m.yz;
    }
    out[i] = kernel_gradient_correction({xx, yy, zz, xy, xz, yz});
  }
}

}  // namespace

void kernel_gradient_corrections(const ParticleSet& particles, const NeighbourList& list,
                                 KernelType kernel, double support_factor, int threads,
                                 std::vector<SymmetricTensor3>& out) {
  with_kernel(kernel, [&](auto k) {
    corrections<decltype(k)>(particles, list, 0.5 * support_factor, threads, out);
  });
}

}  // namespace fourpop
