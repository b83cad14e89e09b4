// A sweep's grid (job/job_service.hpp: SweepAxes, kSweepAxes): its size and its points, the
// cartesian product of the axes over the base spec, the first axis varying slowest.
#include <algorithm>
#include <cstdint>
#include <iterator>

#include "job/job_service.hpp"

namespace fourpop::server {

std::uint64_t sweep_size(const SweepAxes& axes) {
  std::uint64_t size = 1;
  for (const SweepAxis& axis : kSweepAxes) {
    const std::uint64_t n = std::max<std::size_t>(1, (axes.*axis.values).size());
    if (size > UINT64_MAX / n) return UINT64_MAX;
    size *= n;
  }
  return size;
}

std::vector<CollisionSpec> expand_sweep(const CollisionSpec& base, const SweepAxes& axes) {
  std::vector<CollisionSpec> points;
  CollisionSpec point = base;
  // Axis k's values (or the base's one) around every combination of the axes after it.
  const auto expand = [&](const auto& self, std::size_t k) -> void {
    if (k == std::size(kSweepAxes)) {
      points.push_back(point);
      return;
    }
    const SweepAxis& axis = kSweepAxes[k];
    const std::vector<double>& values = axes.*axis.values;
    if (values.empty()) return self(self, k + 1);
    for (double value : values) {
      axis.field(point) = value;
      self(self, k + 1);
    }
  };
  expand(expand, 0);
  return points;
}

}  // namespace fourpop::server
