// fillPairEntries (passes/pair_entries.hpp) for the Godunov pair state through the SIMD lanes of
// simd/godunov_pair_lanes.hpp: the pairs of each thread's rows are gathered, kPairLanes at a time,
// with the lower index a first and x_ab = x_a - x_b, computed together, and written to both
// entries. Values are those of the scalar pair functions bit for bit, so the pass gives the
// results of fillPairEntries with godunovPairState, only faster. 3-D rows choose their pairs in
// lanes too (simd/pair_selection_lanes.hpp, kRowPassesInLanes), shorter rows by the scalar scan.
// The lanes test the mirror only, not rowNeeded(j): with needed rows the lists are built for those
// rows (ForceEvaluator; NeighborList::build, buildRows), so an entry towards a row that is not
// needed has no mirror and the two tests agree.
#pragma once
#include <cstdint>
#include <vector>

#include "gsph/passes/pair_entries.hpp"
#include "gsph/passes/pass_context.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"
#include "gsph/simd/pair_selection_lanes.hpp"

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
  PairSelectionArrays selectionArrays;
  selectionArrays.x = p.x.data()->data();
  selectionArrays.box = laneBoxOf(box);
  selectionArrays.rc2 = rc2;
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
    // The pair (i, j) of entry e with mirror m, x_ab = x_a - x_b with a the lower index.
    auto add = [&](std::size_t i, std::uint32_t j, std::uint64_t e, std::uint64_t m, const Vec<D>& xab, double r2) GSPH_ALWAYS_INLINE {
      if (r2 == 0.0) {  // coincident: no pair axis
        out[e] = coincident;
        if (m != NeighborList<D>::kNoMirror) out[m] = coincident;
        return;
      }
      const bool lowerFirst = i < j;
      const PairParticle<D>& a = s[lowerFirst ? i : j];
      const PairParticle<D>& b = s[lowerFirst ? j : i];
      for (int d = 0; d < D; ++d) {
        lanes.x[d][n] = xab[d];
        lanes.va[d][n] = a.v[d];
        lanes.vb[d][n] = b.v[d];
        lanes.gradVa[d][n] = a.gradV[d];
        lanes.gradVb[d][n] = b.gradV[d];
      }
      lanes.r2[n] = r2;
      lanes.rhoA[n] = a.rho, lanes.rhoB[n] = b.rho, lanes.Pa[n] = a.P, lanes.Pb[n] = b.P;
      lanes.logRhoA[n] = a.logRho, lanes.logRhoB[n] = b.logRho, lanes.Va[n] = a.V, lanes.Vb[n] = b.V;
      if (withHessian || c.secondOrder) {  // e and ds as godunovPairState forms them
        const double ds = std::sqrt(r2);
        const Vec<D> unit = xab * (1.0 / ds);
        if (withHessian) {  // e.(grad grad V) e as godunovPairV2 forms it
          lanes.d2Va[n] = unit.dot(a.hessV * unit);
          lanes.d2Vb[n] = unit.dot(b.hessV * unit);
        }
        if (c.secondOrder) {  // the slopes of reconstructedRiemannStates (4.10); the lanes do the rest
          lanes.dyA[n] = logDensitySlope<D>(a, unit), lanes.duA[n] = velocitySlope<D>(a, unit);
          lanes.dyB[n] = logDensitySlope<D>(b, unit), lanes.duB[n] = velocitySlope<D>(b, unit);
        }
      }
      entry[n] = e;
      mirror[n] = m;
      if (++n == kPairLanes) flush();
    };
    std::vector<std::int64_t> selectedK;
    std::vector<double> selectedX[D], selectedR2;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < N; ++i) {
      if (!rowNeeded(ctx.rows, i)) continue;  // as fillPairEntries with rows
      const auto nbrs = nl.of(i);
      const std::size_t base = nl.offset(i);
      if (kRowPassesInLanes<D>) {  // the row's pairs chosen in lanes (simd/pair_selection_lanes.hpp)
        const std::size_t room = nbrs.size() + kPairSelectionSlack;
        if (selectedK.size() < room) {
          selectedK.resize(room), selectedR2.resize(room);
          for (auto& x : selectedX) x.resize(room);
        }
        PairSelection sel;
        sel.k = selectedK.data(), sel.r2 = selectedR2.data();
        for (int d = 0; d < D; ++d) sel.x[d] = selectedX[d].data();
        const std::uint64_t* mirrors = nl.mirrorsOf(i);
        const std::size_t count = selectRowPairs(D, selectionArrays, i, nbrs.data(), mirrors, nbrs.size(), sel);
        for (std::size_t q = 0; q < count; ++q) {
          const std::size_t k = static_cast<std::size_t>(selectedK[q]);
          Vec<D> xab;
          for (int d = 0; d < D; ++d) xab[d] = selectedX[d][q];
          add(i, nbrs[k], base + k, mirrors[k], xab, selectedR2[q]);
        }
        continue;
      }
      for (std::size_t k = 0; k < nbrs.size(); ++k) {
        const std::uint32_t j = nbrs[k];
        const std::uint64_t m = nl.mirror(base + k);
        if (j < i && m != NeighborList<D>::kNoMirror && rowNeeded(ctx.rows, j)) continue;  // written from j's row
        const Vec<D> xij = box.minimumImage(p.x[i] - p.x[j]);
        const double r2 = squaredLength<D>(xij);
        if (r2 > rc2) continue;  // in the Verlet skin
        add(i, j, base + k, m, i < j ? xij : Vec<D>(-xij), r2);
      }
    }
    if (n) flush();
  }
}

}  // namespace gsph
