// Godunov SPH (docs/equations.md §3-§5; I02; seed eqs. 2, 12): the pair functions of
// schemes/pair_forces.hpp and the registry row. Its solids take the cached pair state
// (passes/solid_pair_state.cpp) instead of the pair-term form.
#include "gsph/passes/godunov_pair_entries.hpp"
#include "gsph/passes/scheme_passes.hpp"
#include "gsph/schemes/scheme_registry.hpp"

namespace gsph {
namespace {

struct GodunovScheme {
  template <int D>
  static double fluidPairScalar(const PairParticle<D>& a, const PairParticle<D>& b, const Vec<D>& xab, double r2,
                                const PairKernels<D>& k, const SchemeOptions& o, const LinearEos& eos) {
    return godunovPairScalar<D>(a, b, xab, r2, k.W2, k.h, o, eos);
  }
};

// The pair scalars c = -2 P* V2 F (§3) through the SIMD lanes where they cover the scheme
// (simd/godunov_pair_lanes.hpp: the same values), else the scalar pass.
template <int D>
void godunovFluidPairScalars(const ParticleSet<D>& p, const PassContext<D>& ctx, const std::vector<PairParticle<D>>& s,
                             std::vector<double>& pairScalar) {
  if (!godunovPairLanesCover(ctx.scheme)) return computeFluidPairScalarsOf<D, GodunovScheme>(p, ctx, s, pairScalar);
  fillGodunovPairEntries<D>(ctx, p, s, pairScalar, 0.0,
                            [](double Pstar, double V2, double F) { return -2.0 * Pstar * V2 * F; });
}

template <int D>
SchemeKernelsOf<D> godunovKernelsOf() {
  SchemeKernelsOf<D> k = schemeKernelsOf<D, GodunovScheme>();
  k.fluidPairScalars = &godunovFluidPairScalars<D>;
  return k;
}

const SchemeKernels& godunovKernels() {
  static const SchemeKernels kernels{godunovKernelsOf<1>(), godunovKernelsOf<2>(), godunovKernelsOf<3>()};
  return kernels;
}

}  // namespace

SchemeInfo godunovSchemeRow() {
  return {"godunov", {}, Method::GodunovSPH,
          "Godunov SPH (Inutsuka 2002): interface pressure P*, V^2_ij, grad W(sqrt(2) h)", CutoffRule::KappaSqrt2H,
          true, "godunov", {"interpolation", "interface_pressure", "scene_parameters.shear_damping (solids)"},
          &godunovKernels()};
}

}  // namespace gsph
