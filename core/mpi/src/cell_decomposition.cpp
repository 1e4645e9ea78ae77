// Cell grid, recursive bisection and halo cells (see mpi/cell_decomposition.hpp).
#include "gsph/mpi/cell_decomposition.hpp"

#include "gsph/neighbors/cell_counts.hpp"

#include <algorithm>
#include <cmath>

namespace gsph::mpi {

template <int D>
std::array<int, D> DecompositionGrid<D>::coords(const Vec<D>& x) const {
  std::array<int, D> c{};
  for (int k = 0; k < D; ++k) {
    const double ck = std::floor((x[k] - origin[k]) / cell[k]);  // clamped before the cast (NaN: 0)
    c[k] = ck >= n[k] - 1 ? n[k] - 1 : (ck >= 0 ? static_cast<int>(ck) : 0);
  }
  return c;
}

template <int D>
std::size_t DecompositionGrid<D>::flat(const std::array<int, D>& c) const {
  std::size_t f = 0;
  for (int k = D - 1; k >= 0; --k) f = f * n[k] + c[k];
  return f;
}

template <int D>
std::array<int, D> DecompositionGrid<D>::unflat(std::size_t f) const {
  std::array<int, D> c{};
  for (int k = 0; k < D; ++k) {
    c[k] = static_cast<int>(f % n[k]);
    f /= n[k];
  }
  return c;
}

template <int D>
std::size_t DecompositionGrid<D>::count() const {
  std::size_t c = 1;
  for (int k = 0; k < D; ++k) c *= n[k];
  return c;
}

template <int D>
DecompositionGrid<D> makeGrid(const Box<D>& box, const Vec<D>& lo, const Vec<D>& hi, double minSide,
                              std::size_t maxCells) {
  DecompositionGrid<D> g;
  g.periodic = box.periodic;
  Vec<D> extent;
  for (int k = 0; k < D; ++k) {
    g.origin[k] = box.periodic[k] ? box.lower[k] : lo[k];
    extent[k] = std::max(box.periodic[k] ? box.length[k] : hi[k] - lo[k], minSide);
    const double cells = std::floor(extent[k] / minSide);
    g.n[k] = cells < double(1 << 20) ? std::max(1, static_cast<int>(cells)) : (1 << 20);
  }
  coarsenCellCounts<D>(g.n, maxCells);
  for (int k = 0; k < D; ++k) g.cell[k] = extent[k] / g.n[k];
  return g;
}

namespace {

template <int D>
struct CellRange {
  std::array<int, D> lo{}, hi{};  // [lo, hi) along each axis
};

template <int D>
void bisect(const DecompositionGrid<D>& g, std::span<const std::uint64_t> weight, CellRange<D> r, int first,
            int ranks, std::vector<int>& owner) {
  int axis = 0;
  for (int k = 1; k < D; ++k)
    if (r.hi[k] - r.lo[k] > r.hi[axis] - r.lo[axis]) axis = k;
  const int width = r.hi[axis] - r.lo[axis];
  if (ranks == 1 || width < 2) {  // one rank, or a slab that cannot be cut: all to `first`
    std::array<int, D> c = r.lo;
    while (true) {
      owner[g.flat(c)] = first;
      int k = 0;
      while (k < D && ++c[k] == r.hi[k]) c[k] = r.lo[k], ++k;
      if (k == D) break;
    }
    return;
  }
  // Weight of each cell plane across the axis.
  std::vector<std::uint64_t> plane(width, 0);
  {
    std::array<int, D> c = r.lo;
    while (true) {
      plane[c[axis] - r.lo[axis]] += weight[g.flat(c)];
      int k = 0;
      while (k < D && ++c[k] == r.hi[k]) c[k] = r.lo[k], ++k;
      if (k == D) break;
    }
  }
  std::uint64_t total = 0;
  for (auto w : plane) total += w;
  const int left = ranks / 2;
  // The cut t (1..width-1) with cum(t) * ranks closest to total * left, the first of equals.
  int best = 1;
  long double bestMiss = -1;
  std::uint64_t cum = 0;
  for (int t = 1; t < width; ++t) {
    cum += plane[t - 1];
    const long double miss = std::abs(static_cast<long double>(cum) * ranks - static_cast<long double>(total) * left);
    if (bestMiss < 0 || miss < bestMiss) bestMiss = miss, best = t;
  }
  CellRange<D> a = r, b = r;
  a.hi[axis] = r.lo[axis] + best;
  b.lo[axis] = r.lo[axis] + best;
  bisect(g, weight, a, first, left, owner);
  bisect(g, weight, b, first + left, ranks - left, owner);
}

}  // namespace

template <int D>
std::vector<int> bisectCells(const DecompositionGrid<D>& g, std::span<const std::uint64_t> weight, int ranks) {
  std::vector<int> owner(g.count(), 0);
  CellRange<D> all;
  all.hi = g.n;
  bisect(g, weight, all, 0, ranks, owner);
  return owner;
}

std::vector<std::uint64_t> rankLoads(std::span<const int> owner, std::span<const std::uint64_t> weight, int ranks) {
  std::vector<std::uint64_t> load(static_cast<std::size_t>(ranks), 0);
  for (std::size_t c = 0; c < owner.size(); ++c) load[static_cast<std::size_t>(owner[c])] += weight[c];
  return load;
}

template <int D>
std::vector<std::uint8_t> haloCells(const DecompositionGrid<D>& g, std::span<const int> owner, int rank,
                                    const std::array<int, D>& reach) {
  const std::size_t N = g.count();
  std::vector<std::uint8_t> mask(N, 0), next(N, 0);
  for (std::size_t c = 0; c < N; ++c) mask[c] = owner[c] == rank ? 1 : 0;
  // Dilation one axis at a time (the Chebyshev neighbourhood is the product of the axes').
  for (int k = 0; k < D; ++k) {
    const int n = g.n[k], s = std::min(reach[k], n);
    std::fill(next.begin(), next.end(), 0);
    for (std::size_t c = 0; c < N; ++c) {
      if (!mask[c]) continue;
      std::array<int, D> cc = g.unflat(c);
      const int c0 = cc[k];
      for (int o = -s; o <= s; ++o) {
        int ck = c0 + o;
        if (g.periodic[k]) ck = ((ck % n) + n) % n;
        else if (ck < 0 || ck >= n) continue;
        cc[k] = ck;
        next[g.flat(cc)] = 1;
      }
    }
    mask.swap(next);
  }
  return mask;
}

#define GSPH_INSTANTIATE(D)                                                                                      \
  template struct DecompositionGrid<D>;                                                                          \
  template DecompositionGrid<D> makeGrid<D>(const Box<D>&, const Vec<D>&, const Vec<D>&, double, std::size_t); \
  template std::vector<int> bisectCells<D>(const DecompositionGrid<D>&, std::span<const std::uint64_t>, int);   \
  template std::vector<std::uint8_t> haloCells<D>(const DecompositionGrid<D>&, std::span<const int>, int,       \
                                                  const std::array<int, D>&);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph::mpi
