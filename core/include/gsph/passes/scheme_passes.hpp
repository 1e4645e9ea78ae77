// The passes that call a scheme's pair functions, instantiated per scheme (schemes/scheme_kernels.hpp):
// included only by the files that declare a scheme's registry row (core/src/schemes/*_scheme.cpp).
#pragma once
#include <vector>

#include "gsph/passes/pair_entries.hpp"
#include "gsph/schemes/scheme_kernels.hpp"

namespace gsph {

// Per neighbour entry (i, j) within the cut-off: the scalar c_ab of the pair's acceleration
// a_a = c_ab x_ab per unit m_b, evaluated once with a = min(i, j). Coincident particles (r = 0)
// have no pair axis and exert no force on each other (c = 0, where Godunov SPH's 1/|x_ij| gave NaN).
template <int D, class Scheme>
void computeFluidPairScalarsOf(const ParticleSet<D>& p, const PassContext<D>& ctx,
                               const std::vector<PairParticle<D>>& s, std::vector<double>& pairScalar) {
  const PairKernels<D> k(ctx.kernel.h, ctx.kernel.kappa);
  auto scalar = [&](std::size_t a, std::size_t b, const Vec<D>& xab, double r2) GSPH_ALWAYS_INLINE {
    return Scheme::template fluidPairScalar<D>(s[a], s[b], xab, r2, k, ctx.scheme, ctx.eos);
  };
  fillPairEntries<D>(ctx.neighbors, ctx.box, p, ctx.cutoff * ctx.cutoff, pairScalar,
                     [&](std::size_t i, std::size_t j, const Vec<D>& xij, double r2) GSPH_ALWAYS_INLINE {
                       if (r2 == 0.0) return 0.0;
                       return i < j ? scalar(i, j, xij, r2) : scalar(j, i, Vec<D>(-xij), r2);
                     }, ctx.rows);
}

// A scheme without solidPairTerm (Godunov SPH, whose solids take the cached pair state of
// passes/solid_pair_state.cpp) gets none.
template <int D, class Scheme>
SchemeKernelsOf<D> schemeKernelsOf() {
  SchemeKernelsOf<D> k{&computeFluidPairScalarsOf<D, Scheme>, &Scheme::template fluidPairScalar<D>, nullptr};
  if constexpr (requires { &Scheme::template solidPairTerm<D>; }) k.solidPairTerm = &Scheme::template solidPairTerm<D>;
  return k;
}

// The kernels of a scheme type, made once (the registry row points to them).
template <class Scheme>
const SchemeKernels& kernelsOf() {
  static const SchemeKernels kernels{schemeKernelsOf<1, Scheme>(), schemeKernelsOf<2, Scheme>(),
                                     schemeKernelsOf<3, Scheme>()};
  return kernels;
}

}  // namespace gsph
