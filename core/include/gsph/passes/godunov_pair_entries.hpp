// fillPairEntries (passes/pair_entries.hpp) for the Godunov pair state through the SIMD lanes of
// simd/godunov_pair_lanes.hpp: the pairs of each thread's rows are gathered, kPairLanes at a time,
// with the lower index a first and x_ab = x_a - x_b, computed together, and written to both
// entries. Values are those of the scalar pair functions bit for bit, so the pass gives the
// results of fillPairEntries with godunovPairState, only faster.
#pragma once
#include <cstdint>
#include <vector>

#include "gsph/passes/pair_entries.hpp"
#include "gsph/passes/pass_context.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"

namespace gsph {

template <int D>
GodunovPairConstants godunovPairConstants(const PassContext<D>& ctx) {
  const GaussianKernel<D> W2 = ctx.kernelSqrt2H();
  GodunovPairConstants c;
  c.dimension = D;
  c.h = ctx.kernel.h;
  c.invH2Sqrt2 = W2.invH2();
  c.cutoff2Sqrt2 = W2.cutoff2();
  c.normSqrt2 = W2.W0();
  c.Cs = ctx.eos.Cs;
  c.rho0 = ctx.eos.rho0;
  c.riemann = ctx.scheme.interfacePressure == InterfacePressure::Riemann;
  c.secondOrder = c.riemann && ctx.scheme.reconstruction != Reconstruction::First;
  c.reconstructionDt = ctx.scheme.reconstruction == Reconstruction::SecondCentred ? ctx.scheme.reconstructionDt : 0.0;
  c.positive = ctx.scheme.interpolation.positive;
  c.nonPositive = ctx.scheme.interpolation.nonPositive;
  c.safeguard = ctx.scheme.interpolation.safeguard;
  return c;
}

// out[e] = result(P*, V2, F) for every entry within rc2 of a pair at r > 0, coincident for r = 0.
template <int D, class T, class Result>
void fillGodunovPairEntries(const PassContext<D>& ctx, const ParticleSet<D>& p, const std::vector<PairParticle<D>>& s,
                            std::vector<T>& out, const T& coincident, Result&& result) {
  const NeighborList<D>& nl = ctx.neighbors;
  const Box<D>& box = ctx.box;
  const double rc2 = ctx.cutoff * ctx.cutoff;
  const GodunovPairConstants c = godunovPairConstants(ctx);
  const std::size_t N = p.size();
  const bool withHessian = c.quintic();
  out.resize(nl.totalPairs());
#pragma omp parallel
  {
    GodunovPairLanes lanes;
    std::uint64_t entry[kPairLanes], mirror[kPairLanes];
    std::size_t n = 0;
    auto flush = [&] {
      computeGodunovPairLanes(lanes, n, c);
      for (std::size_t q = 0; q < n; ++q) {
        const T value = result(lanes.Pstar[q], lanes.V2[q], lanes.F[q]);
        out[entry[q]] = value;
        if (mirror[q] != NeighborList<D>::kNoMirror) out[mirror[q]] = value;
      }
      n = 0;
    };
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < N; ++i) {
      if (!rowNeeded(ctx.rows, i)) continue;  // as fillPairEntries with rows
      const auto nbrs = nl.of(i);
      const std::size_t base = nl.offset(i);
      for (std::size_t k = 0; k < nbrs.size(); ++k) {
        const std::uint32_t j = nbrs[k];
        const std::uint64_t m = nl.mirror(base + k);
        if (j < i && m != NeighborList<D>::kNoMirror && rowNeeded(ctx.rows, j)) continue;  // written from j's row
        const Vec<D> xij = box.minimumImage(p.x[i] - p.x[j]);
        const double r2 = squaredLength<D>(xij);
        if (r2 > rc2) continue;  // in the Verlet skin
        if (r2 == 0.0) {         // coincident: no pair axis
          out[base + k] = coincident;
          if (m != NeighborList<D>::kNoMirror) out[m] = coincident;
          continue;
        }
        const bool lowerFirst = i < j;
        const PairParticle<D>& a = s[lowerFirst ? i : j];
        const PairParticle<D>& b = s[lowerFirst ? j : i];
        for (int d = 0; d < D; ++d) {
          lanes.x[d][n] = lowerFirst ? xij[d] : -xij[d];
          lanes.va[d][n] = a.v[d];
          lanes.vb[d][n] = b.v[d];
          lanes.gradVa[d][n] = a.gradV[d];
          lanes.gradVb[d][n] = b.gradV[d];
        }
        lanes.r2[n] = r2;
        lanes.rhoA[n] = a.rho, lanes.rhoB[n] = b.rho, lanes.Pa[n] = a.P, lanes.Pb[n] = b.P;
        lanes.logRhoA[n] = a.logRho, lanes.logRhoB[n] = b.logRho, lanes.Va[n] = a.V, lanes.Vb[n] = b.V;
        if (withHessian || c.secondOrder) {  // e and ds as godunovPairState forms them
          const Vec<D> xab = lowerFirst ? xij : Vec<D>(-xij);
          const double ds = std::sqrt(r2);
          const Vec<D> e = xab * (1.0 / ds);
          if (withHessian) {  // e.(grad grad V) e as godunovPairV2 forms it
            lanes.d2Va[n] = e.dot(a.hessV * e);
            lanes.d2Vb[n] = e.dot(b.hessV * e);
          }
          if (c.secondOrder) {  // the slopes of reconstructedRiemannStates (4.10); the lanes do the rest
            lanes.dyA[n] = logDensitySlope<D>(a, e), lanes.duA[n] = velocitySlope<D>(a, e);
            lanes.dyB[n] = logDensitySlope<D>(b, e), lanes.duB[n] = velocitySlope<D>(b, e);
          }
        }
        entry[n] = base + k;
        mirror[n] = m;
        if (++n == kPairLanes) flush();
      }
    }
    if (n) flush();
  }
}

}  // namespace gsph
