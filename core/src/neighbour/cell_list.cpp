#include "fourpop/neighbour/cell_list.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#endif

#include "rows_in_parallel.hpp"

namespace fourpop {
namespace {

// What the candidate filter reads: the coordinates and h in cell order, the particle indices
// in that order, and particle i.
struct CandidateInput {
  const double *xs, *ys, *zs, *hs;
  const std::uint32_t* sorted;
  double xi, yi, zi, hi, half_support, skin;
  std::uint32_t i;
};

constexpr std::uint32_t kMaxCellCoordinate = (1u << 21) - 1;

std::uint64_t spread_bits(std::uint64_t v) noexcept {
  v &= 0x1fffff;
  v = (v | v << 32) & 0x1f00000000ffffULL;
  v = (v | v << 16) & 0x1f0000ff0000ffULL;
  v = (v | v << 8) & 0x100f00f00f00f00fULL;
  v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
  v = (v | v << 2) & 0x1249249249249249ULL;
  return v;
}

std::uint64_t compact_bits(std::uint64_t v) noexcept {
  v &= 0x1249249249249249ULL;
  v = (v ^ (v >> 2)) & 0x10c30c30c30c30c3ULL;
  v = (v ^ (v >> 4)) & 0x100f00f00f00f00fULL;
  v = (v ^ (v >> 8)) & 0x1f0000ff0000ffULL;
  v = (v ^ (v >> 16)) & 0x1f00000000ffffULL;
  v = (v ^ (v >> 32)) & 0x1fffff;
  return v;
}

// Coordinates beyond 2²¹ cells from the origin are clamped to the last cell: still correct
// (clamped particles only share cells with each other and their true neighbours, which are
// clamped too or in the adjacent cell), merely slower, and only for runs spread over more than
// two million cells per axis.
std::uint32_t cell_coordinate(double x, double origin, double inv_cell) noexcept {
  const double c = std::floor((x - origin) * inv_cell);
  if (!(c > 0)) return 0;
  if (c >= double(kMaxCellCoordinate)) return kMaxCellCoordinate;
  return std::uint32_t(c);
}

// Appends to `row` the sorted[k] of candidates k in [b, e) within the pair's support plus the
// skin of i (and not i itself), in order; returns how many. The scalar form, for every CPU:
std::size_t append_within_scalar(const CandidateInput& c, std::uint32_t b, std::uint32_t e,
                                 std::uint32_t* row) {
  std::size_t count = 0;
  // Branch-free: every candidate is written, the count advances for neighbours only.
  for (std::uint32_t k = b; k < e; ++k) {
    const double ddx = c.xi - c.xs[k], ddy = c.yi - c.ys[k], ddz = c.zi - c.zs[k];
    const double support = c.half_support * (c.hi + c.hs[k]) + c.skin;
    const std::uint32_t j = c.sorted[k];
    row[count] = j;
    count += (ddx * ddx + ddy * ddy + ddz * ddz < support * support) & (j != c.i);
  }
  return count;
}

#if defined(__GNUC__) && defined(__x86_64__)
// The same with AVX-512 (F and VL), eight candidates at a time: the kept indices are
// compress-stored in order. The arithmetic is the scalar form's, operation for operation (no FMA;
// the default build's scalar form has none either), so the list is the same bit for bit.
__attribute__((target("avx512f,avx512vl"))) std::size_t append_within_avx512(
    const CandidateInput& c, std::uint32_t b, std::uint32_t e, std::uint32_t* row) {
  const __m512d xi = _mm512_set1_pd(c.xi), yi = _mm512_set1_pd(c.yi), zi = _mm512_set1_pd(c.zi);
  const __m512d hi = _mm512_set1_pd(c.hi), half = _mm512_set1_pd(c.half_support);
  const __m512d skin = _mm512_set1_pd(c.skin);
  const __m256i self = _mm256_set1_epi32(int(c.i));
  std::size_t count = 0;
  for (std::uint32_t k = b; k < e; k += 8) {
    const __mmask8 valid = e - k >= 8 ? __mmask8(0xff) : __mmask8((1u << (e - k)) - 1);
    const __m512d dx = _mm512_sub_pd(xi, _mm512_maskz_loadu_pd(valid, c.xs + k));
    const __m512d dy = _mm512_sub_pd(yi, _mm512_maskz_loadu_pd(valid, c.ys + k));
    const __m512d dz = _mm512_sub_pd(zi, _mm512_maskz_loadu_pd(valid, c.zs + k));
    const __m512d support = _mm512_add_pd(
        _mm512_mul_pd(half, _mm512_add_pd(hi, _mm512_maskz_loadu_pd(valid, c.hs + k))), skin);
    const __m512d r2 = _mm512_add_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)),
                                     _mm512_mul_pd(dz, dz));
    const __m256i j = _mm256_maskz_loadu_epi32(valid, c.sorted + k);
    const __mmask8 keep =
        _mm512_mask_cmp_pd_mask(valid, r2, _mm512_mul_pd(support, support), _CMP_LT_OQ) &
        _mm256_cmpneq_epi32_mask(j, self);
    _mm256_mask_compressstoreu_epi32(row + count, keep, j);
    count += std::size_t(__builtin_popcount(keep));
  }
  return count;
}
#endif

}  // namespace

std::uint64_t morton_key(std::uint32_t cx, std::uint32_t cy, std::uint32_t cz) noexcept {
  return spread_bits(cx) | spread_bits(cy) << 1 | spread_bits(cz) << 2;
}

void CellList::build(std::span<const double> x, std::span<const double> y,
                     std::span<const double> z, double cell_size) {
  if (!(cell_size > 0)) throw std::invalid_argument("CellList: cell size must be positive");
  const std::size_t n = x.size();
  cell_size_ = cell_size;
  const double inv_cell = 1.0 / cell_size;
  origin_[0] = origin_[1] = origin_[2] = 0;
  if (n > 0) {
    // One cell of margin below the minimum so that neighbour coordinates never go negative.
    origin_[0] = *std::min_element(x.begin(), x.end()) - cell_size;
    origin_[1] = *std::min_element(y.begin(), y.end()) - cell_size;
    origin_[2] = *std::min_element(z.begin(), z.end()) - cell_size;
  }
  particle_keys_.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    particle_keys_[i] = morton_key(cell_coordinate(x[i], origin_[0], inv_cell),
                                   cell_coordinate(y[i], origin_[1], inv_cell),
                                   cell_coordinate(z[i], origin_[2], inv_cell));
  sorted_.resize(n);
  std::iota(sorted_.begin(), sorted_.end(), 0u);
  // Stable on (key, index): between re-sorts the particle set is nearly in key order already.
  std::sort(sorted_.begin(), sorted_.end(), [this](std::uint32_t a, std::uint32_t b) {
    return particle_keys_[a] < particle_keys_[b] ||
           (particle_keys_[a] == particle_keys_[b] && a < b);
  });
  cell_keys_.clear();
  cell_begin_.clear();
  particle_cell_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint64_t key = particle_keys_[sorted_[k]];
    if (cell_keys_.empty() || cell_keys_.back() != key) {
      cell_keys_.push_back(key);
      cell_begin_.push_back(std::uint32_t(k));
    }
    particle_cell_[sorted_[k]] = std::uint32_t(cell_keys_.size() - 1);
  }
  cell_begin_.push_back(std::uint32_t(n));
}

void CellList::neighbours(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::span<const double> h,
                          double support_factor, int threads, NeighbourList& out,
                          double skin) const {
  const std::size_t n = x.size();
  if (particle_keys_.size() != n)
    throw std::logic_error("CellList::neighbours: cell list built for another particle count");
  const double max_h = n ? *std::max_element(h.begin(), h.end()) : 0.0;
  if (!(skin >= 0)) throw std::invalid_argument("CellList::neighbours: negative skin");
  if (support_factor * max_h + skin > cell_size_ * (1 + 1e-12))
    throw std::logic_error("CellList::neighbours: cells smaller than the kernel support");

  // The 27 neighbour cell ranges of each occupied cell, found once per cell.
  const std::size_t cells = cell_keys_.size();
  std::vector<std::uint32_t> ranges(cells * 27 * 2);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t c = 0; c < cells; ++c) {
    const std::uint64_t key = cell_keys_[c];
    const std::int64_t cx = std::int64_t(compact_bits(key));
    const std::int64_t cy = std::int64_t(compact_bits(key >> 1));
    const std::int64_t cz = std::int64_t(compact_bits(key >> 2));
    int slot = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          std::uint32_t begin = 0, end = 0;
          const std::int64_t nx = cx + dx, ny = cy + dy, nz = cz + dz;
          if (nx >= 0 && ny >= 0 && nz >= 0 && nx <= kMaxCellCoordinate &&
              ny <= kMaxCellCoordinate && nz <= kMaxCellCoordinate) {
            const std::uint64_t nkey =
                morton_key(std::uint32_t(nx), std::uint32_t(ny), std::uint32_t(nz));
            const auto it = std::lower_bound(cell_keys_.begin(), cell_keys_.end(), nkey);
            if (it != cell_keys_.end() && *it == nkey) {
              const std::size_t nc = std::size_t(it - cell_keys_.begin());
              begin = cell_begin_[nc];
              end = cell_begin_[nc + 1];
            }
          }
          ranges[(c * 27 + slot) * 2] = begin;
          ranges[(c * 27 + slot) * 2 + 1] = end;
          ++slot;
        }
  }

  // Copies of the coordinates in cell order: the candidate loops below then stream through
  // contiguous memory instead of gathering through the index array.
  std::vector<double> xs(n), ys(n), zs(n), hs(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t i = sorted_[k];
    xs[k] = x[i], ys[k] = y[i], zs[k] = z[i], hs[k] = h[i];
  }

  const double half_support = 0.5 * support_factor;
  const double margin = 1e-9 * cell_size_;
#if defined(__GNUC__) && defined(__x86_64__)
  const auto append = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl")
                          ? append_within_avx512
                          : append_within_scalar;
#else
  const auto append = append_within_scalar;
#endif
  auto candidates = [&](std::size_t i) {
    const std::uint32_t* cell_ranges = &ranges[std::size_t(particle_cell_[i]) * 54];
    std::size_t count = 0;
    for (int slot = 0; slot < 27; ++slot)
      count += cell_ranges[2 * slot + 1] - cell_ranges[2 * slot];
    return count;
  };
  auto fill = [&](std::size_t i, std::uint32_t* row) {
    const double xi = x[i], yi = y[i], zi = z[i], hi = h[i];
    const CandidateInput input{
        xs.data(), ys.data(), zs.data(), hs.data(),    sorted_.data(), xi,
        yi,        zi,        hi,        half_support, skin,           std::uint32_t(i)};
    const std::size_t cell = particle_cell_[i];
    const std::uint32_t* cell_ranges = &ranges[cell * 54];
    // The distance from i to each of the 27 cells, per axis: 0 for its own column, else the
    // gap to the near face. A cell farther than the largest support of i (with the largest h
    // of any j) holds no neighbour and is skipped; at cells of one support that is about a
    // quarter of the candidates. An axis where i lies outside its cell's box (a clamped
    // coordinate) skips nothing.
    const double reach = half_support * (hi + max_h) + skin;
    double gap[3][3];
    const double position[3] = {xi, yi, zi};
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = origin_[axis] + double(compact_bits(cell_keys_[cell] >> axis)) * cell_size_;
      const double below = position[axis] - lo, above = lo + cell_size_ - position[axis];
      const bool inside = below >= 0 && above >= 0;
      gap[axis][0] = inside ? std::max(0.0, below - margin) : 0.0;
      gap[axis][1] = 0;
      gap[axis][2] = inside ? std::max(0.0, above - margin) : 0.0;
    }
    std::size_t count = 0;
    int slot = 0;
    for (int dz = 0; dz < 3; ++dz)
      for (int dy = 0; dy < 3; ++dy)
        for (int dx = 0; dx < 3; ++dx, ++slot) {
          const double gx = gap[0][dx], gy = gap[1][dy], gz = gap[2][dz];
          if (gx * gx + gy * gy + gz * gz >= reach * reach) continue;
          const std::uint32_t b = cell_ranges[2 * slot], e = cell_ranges[2 * slot + 1];
          count += append(input, b, e, row + count);
        }
    return count;
  };
  // ~52 neighbours a row, ~75 with the integrator's skin.
  write_rows_in_parallel(n, threads, 80, candidates, fill, out);
}

}  // namespace fourpop
