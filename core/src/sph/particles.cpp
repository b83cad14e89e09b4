#include "fourpop/sph/particles.hpp"

namespace fourpop {

void ParticleSet::resize(std::size_t n) {
  for_each_array_pair(*this, *this, [n](auto& a, const auto&) { a.resize(n); });
}

void ParticleSet::push_back_from(const ParticleSet& other, std::size_t i) {
  for_each_array_pair(*this, other, [i](auto& a, const auto& b) { a.push_back(b[i]); });
}

void ParticleSet::permute(const std::vector<std::uint32_t>& order) {
  for_each_array_pair(*this, *this, [&order](auto& a, const auto&) {
    std::remove_reference_t<decltype(a)> sorted(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) sorted[k] = a[order[k]];
    a.swap(sorted);
  });
}

}  // namespace fourpop
