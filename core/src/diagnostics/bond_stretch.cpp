// Initial nearest-neighbour bonds, their stretch and the smallest pair distance (see
// diagnostics/bond_stretch.hpp; docs/equations.md (10.2), (10.3)).
#include "gsph/diagnostics/bond_stretch.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gsph {

template <int D>
std::vector<Bond> nearestNeighbourBonds(std::span<const Vec<D>> x, const Box<D>& box, const NeighborList<D>& neighbors) {
  const std::size_t n = x.size();
  std::vector<double> nearest(n, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : neighbors.of(i)) nearest[i] = std::min(nearest[i], box.minimumImage(x[j] - x[i]).norm());
  std::vector<Bond> bonds;
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t j : neighbors.of(i)) {
      if (j <= i) continue;
      const double r = box.minimumImage(x[j] - x[i]).norm();
      if (r <= (1 + kNearestSlack) * nearest[i] || r <= (1 + kNearestSlack) * nearest[j])
        bonds.push_back({static_cast<std::uint32_t>(i), j, r});
    }
  return bonds;
}

template <int D>
double maxBondStretch(std::span<const Vec<D>> x, const Box<D>& box, std::span<const Bond> bonds) {
  double worst = 0;
  for (const Bond& b : bonds) worst = std::max(worst, box.minimumImage(x[b.j] - x[b.i]).norm() / b.length);
  return worst;
}

template <int D>
double minPairDistance(std::span<const Vec<D>> x, const Box<D>& box, const NeighborList<D>& neighbors) {
  // The minimum is exact, so the threads' minima combined give the serial loop's value.
  double r2 = std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(min : r2)
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::uint32_t j : neighbors.of(i)) r2 = std::min(r2, box.minimumImage(x[j] - x[i]).squaredNorm());
  return std::sqrt(r2);
}

#define GSPH_BONDS(D)                                                                                          \
  template std::vector<Bond> nearestNeighbourBonds<D>(std::span<const Vec<D>>, const Box<D>&,                  \
                                                      const NeighborList<D>&);                                 \
  template double maxBondStretch<D>(std::span<const Vec<D>>, const Box<D>&, std::span<const Bond>);            \
  template double minPairDistance<D>(std::span<const Vec<D>>, const Box<D>&, const NeighborList<D>&);
GSPH_BONDS(1)
GSPH_BONDS(2)
GSPH_BONDS(3)
#undef GSPH_BONDS

}  // namespace gsph
