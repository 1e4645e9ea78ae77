// Count of the pairs with a negative spline V (see diagnostics/negative_volume.hpp).
#include "gsph/diagnostics/negative_volume.hpp"

#include <cmath>

namespace gsph {

template <int D>
std::uint64_t countNegativeVolumePairs(const std::vector<PairParticle<D>>& states, const std::vector<Vec<D>>& x,
                                       const Box<D>& box, const NeighborList<D>& neighbors, double cutoff, double h,
                                       const SchemeOptions& scheme, const LinearEos& eos, const std::uint8_t* rows) {
  const bool splines = scheme.method == Method::GodunovSPH &&
                       (scheme.interpolation.positive != Interpolation::Linear ||
                        scheme.interpolation.nonPositive != Interpolation::Linear);
  if (!splines || states.size() != x.size()) return 0;
  const double rc2 = cutoff * cutoff;
  const bool quintic = scheme.interpolation.positive == Interpolation::Quintic ||
                       scheme.interpolation.nonPositive == Interpolation::Quintic;
  // Whether the spline of either sign's interpolation goes negative on the pair, with the axis
  // states godunovPairV2 forms: where neither does, the pair cannot fall back whatever the sign of
  // P*, and its Riemann solve is skipped (the count is that of the full pair state).
  auto eitherSplineGoesNegative = [&](const PairParticle<D>& a, const PairParticle<D>& b, const Vec<D>& xij, double r2) {
    const double ds = std::sqrt(r2);
    const Vec<D> e = xij * (1.0 / ds);
    AxisState si{a.V, e.dot(a.gradV), 0.0}, sj{b.V, e.dot(b.gradV), 0.0};
    if (quintic) {
      si.d2V = e.dot(a.hessV * e);
      sj.d2V = e.dot(b.hessV * e);
    }
    for (const Interpolation interp : {scheme.interpolation.positive, scheme.interpolation.nonPositive}) {
      AxisState ai = si, aj = sj;
      if (interp != Interpolation::Quintic) ai.d2V = aj.d2V = 0.0;
      if (splineVolumeGoesNegative(interp, ai, aj, ds)) return true;
    }
    return false;
  };
  std::uint64_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (rows && !rows[i]) continue;
    const auto nbrs = neighbors.of(i);
    for (const std::uint32_t j : nbrs) {
      if (j <= i) continue;  // each pair once, from the lower index
      const Vec<D> xij = box.minimumImage(Vec<D>(x[i] - x[j]));
      const double r2 = xij.squaredNorm();
      if (r2 > rc2 || r2 == 0.0) continue;
      if (!eitherSplineGoesNegative(states[i], states[j], xij, r2)) continue;
      if (godunovPairState<D>(states[i], states[j], xij, r2, h, scheme, eos).negativeVolume) ++count;
    }
  }
  return count;
}

#define GSPH_INSTANTIATE(D)                                                                                     \
  template std::uint64_t countNegativeVolumePairs<D>(const std::vector<PairParticle<D>>&,                      \
                                                     const std::vector<Vec<D>>&, const Box<D>&,                \
                                                     const NeighborList<D>&, double, double, const SchemeOptions&, \
                                                     const LinearEos&, const std::uint8_t*);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
