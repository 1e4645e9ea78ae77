// Solid pair state and the standard-SPH pair term seen from either particle (see
// passes/solid_forces.hpp).
#include "gsph/passes/godunov_pair_entries.hpp"
#include "gsph/passes/pair_entries.hpp"
#include "gsph/passes/solid_forces.hpp"
#include "solid_pair_term.hpp"

namespace gsph {

template <int D>
void fillArtificialStress(const ParticleSet<D>& p, const SchemeOptions& scheme, std::vector<Mat<D>>& R) {
  if (scheme.method != Method::ArtificialStressSPH) {
    R.clear();
    return;
  }
  R.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    R[i] = artificialStressTensor<D>(totalStress<D>(p.P[i], p.S[i]), p.rho[i], scheme.artificialStressEpsilon);
}

// Godunov pair scalars (P*, V2 F), once per pair with the lower index first and
// stored in both particles' entries: the gathers read them instead of evaluating every pair from
// both sides, with the values, and so the results, bit for bit those of evaluating both sides.
template <int D>
void computeSolidPairState(const ParticleSet<D>& p, const PassContext<D>& ctx, const SolidPassInputs<D>& in,
                           std::vector<SolidPairCache>& cache) {
  const auto& s = in.states;
  if (godunovPairLanesCover(ctx.scheme)) {  // SIMD lanes, the same values
    fillGodunovPairEntries<D>(ctx, p, s, cache, SolidPairCache{{0.0, 0.0}},
                              [](double Pstar, double V2, double F) { return SolidPairCache{{Pstar, V2 * F}}; });
    return;
  }
  const GaussianKernel<D> W2 = ctx.kernelSqrt2H();
  const double h = ctx.kernel.h;
  auto scalars = [&](std::size_t a, std::size_t b, const Vec<D>& xab) GSPH_ALWAYS_INLINE {
    return godunovSolidScalars<D>(s[a], s[b], xab, W2, h, ctx.scheme, ctx.eos);
  };
  fillPairEntries<D>(ctx.neighbors, ctx.box, p, ctx.cutoff * ctx.cutoff, cache,
                     [&](std::size_t i, std::size_t j, const Vec<D>& xij, double r2) GSPH_ALWAYS_INLINE {
                       SolidPairCache c;
                       // Coincident particles (r = 0) have no pair axis: they get no weight (g = 0), not 0/0.
                       if (r2 == 0.0) c.scalars = {0.0, 0.0};
                       else c.scalars = i < j ? scalars(i, j, xij) : scalars(j, i, Vec<D>(-xij));
                       return c;
                     }, ctx.rows);
}

#define GSPH_INSTANTIATE(D)                                                                                     \
  template void fillArtificialStress<D>(const ParticleSet<D>&, const SchemeOptions&, std::vector<Mat<D>>&);    \
  template void computeSolidPairState<D>(const ParticleSet<D>&, const PassContext<D>&, const SolidPassInputs<D>&, \
                                         std::vector<SolidPairCache>&);
GSPH_INSTANTIATE(1)
GSPH_INSTANTIATE(2)
GSPH_INSTANTIATE(3)
#undef GSPH_INSTANTIATE

}  // namespace gsph
