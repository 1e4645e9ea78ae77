// Count of the pairs with a negative spline V (see diagnostics/negative_volume.hpp).
#include "gsph/diagnostics/negative_volume.hpp"

namespace gsph {

template <int D>
std::uint64_t countNegativeVolumePairs(const std::vector<PairParticle<D>>& states, const std::vector<Vec<D>>& x,
                                       const Box<D>& box, const NeighborList<D>& neighbors, double cutoff, double h,
                                       const SchemeOptions& scheme, const LinearEos& eos) {
  const bool splines = scheme.method == Method::GodunovSPH &&
                       (scheme.interpolation.positive != Interpolation::Linear ||
                        scheme.interpolation.nonPositive != Interpolation::Linear);
  if (!splines || states.size() != x.size()) return 0;
  const double rc2 = cutoff * cutoff;
  std::uint64_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto nbrs = neighbors.of(i);
    for (const std::uint32_t j : nbrs) {
      if (j <= i) continue;  // each pair once, from the lower index
      const Vec<D> xij = box.minimumImage(Vec<D>(x[i] - x[j]));
      const double r2 = xij.squaredNorm();
      if (r2 > rc2 || r2 == 0.0) continue;
      if (godunovPairState<D>(states[i], states[j], xij, r2, h, scheme, eos).negativeVolume) ++count;
    }
  }
  return count;
}

#define GSPH_INSTANTIATE(D)                                                                                     \
  template std::uint64_t countNegativeVolumePairs<D>(const std::vector<PairParticle<D>>&,                      \
                                                     const std::vector<Vec<D>>&, const Box<D>&,                \
                                                     const NeighborList<D>&, double, double, const SchemeOptions&, \
                                                     const LinearEos&);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
