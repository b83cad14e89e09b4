#include "fourpop/sph/kernel_gradient_correction.hpp"

#include <algorithm>

#include "fourpop/kernel/smoothing_kernel.hpp"
#include "fourpop/sph/pair_terms.hpp"

namespace fourpop {

SymmetricTensor3 kernel_gradient_correction(const SymmetricTensor3& b) noexcept {
  const double det = b.determinant();
  if (!(det >= kMinMomentDeterminant)) return SymmetricTensor3::identity();
  return b.adjugate() * (1.0 / det);
}

Tensor3 corrected_velocity_gradient(const Tensor3& g, const SymmetricTensor3& l) noexcept {
  return g * l;
}

namespace {

template <class K>
void corrections(const ParticleSet& p, const NeighbourList& list, double half_support, int threads,
                 std::vector<SymmetricTensor3>& out) {
  const std::size_t n = p.size();
  out.resize(n);
#pragma omp parallel for schedule(dynamic, 256) num_threads(std::max(threads, 1))
  for (std::size_t i = 0; i < n; ++i) {
    SymmetricTensor3 moment;
    for (std::uint64_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::uint32_t j = list.neighbours[k];
      const PairVector d{p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      const PairKernel kernel = pair_kernel<K>(pair_dot(d, d), p.smoothing_length[i],
                                               p.smoothing_length[j], half_support);
      moment += kernel_moment_term(p.mass[j] / p.density[j], kernel.gradient, d);
    }
    out[i] = kernel_gradient_correction(moment);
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
