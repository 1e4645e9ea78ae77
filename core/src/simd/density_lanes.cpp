// The density pass's per-entry work in SIMD lanes (see simd/density_lanes.hpp), compiled once per
// instruction set by Highway's foreach_target and chosen at run time; no FMA contraction.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/density_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>

#include "gsph/kernel/portable_exp.hpp"
#include "gsph/simd/density_lanes.hpp"
#include "simd/portable_exp_lanes-inl.h"
#include "simd/row_geometry_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Entries are taken kChunk at a time in two sweeps: the first forms x_ij and r2 and keeps, in
// list order, the entries within the cut-off (in 3-D about a third of a row built for kappa
// sqrt(2) h plus the skin); the second forms W and the terms of those alone. The entries outside
// have W = 0 and add +0 to the sums, so leaving them out changes no bit.
constexpr std::size_t kChunk = 256;

template <int D>
void densityRowOf(const DensityRowArrays& a, std::size_t i, const std::uint32_t* nbrs, std::size_t n,
                  DensityRowWanted wanted, double* kernelValues, DensityRowSums& sums) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<std::int64_t, decltype(d)> di;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
  const std::size_t N = hn::Lanes(d);
  const RowGeometry<D, decltype(d)> row(d, a.x, i, a.box.length, a.box.periodic);
  V vi[D];
  for (int k = 0; k < D; ++k) vi[k] = hn::Set(d, a.v[D * i + k]);
  const V cut = hn::Set(d, a.cutoff2), scale = hn::Set(d, a.invH2), w0 = hn::Set(d, a.norm);
  const V lowest = hn::Set(d, PortableExpConstants::kMin), factor = hn::Set(d, -2.0 * a.invH2);
  const auto iota = hn::Iota(di, 0);
  // The kept entries of a chunk, with a vector's room past them (CompressStore writes whole vectors).
  alignas(64) std::int64_t keptK[kChunk + kMax], keptJ[kChunk + kMax];
  alignas(64) double keptX[D][kChunk + kMax], keptR2[kChunk + kMax];
  alignas(64) double w[kMax], rhoTerm[kMax], gradTerm[D][kMax] = {}, lTerm[D * D][kMax] = {};
  // The sums in locals (in the caller's struct they would go through memory at every add).
  double rho = sums.rho, gradRho[D], sumL[D * D];
  for (int k = 0; k < D; ++k) gradRho[k] = sums.gradRho[k];
  for (int e = 0; e < D * D; ++e) sumL[e] = sums.sumL[e];
  std::fill(kernelValues, kernelValues + n, 0.0);  // W of the entries outside the cut-off
  for (std::size_t chunk = 0; chunk < n; chunk += kChunk) {
    const std::size_t end = std::min(n, chunk + kChunk);
    std::size_t kept = 0;
    for (std::size_t at = chunk; at < end; at += N) {
      const std::size_t m = std::min(N, end - at);
      const auto j = loadRowIndices(d, nbrs, at, m, i);  // lanes beyond the chunk: particle i, not kept
      V x[D];
      const V r2 = row.displacement(d, row.offsets(j), x);
      const auto inside = hn::And(hn::FirstN(d, m), hn::Not(hn::Gt(r2, cut)));
      const auto insideI = hn::RebindMask(di, inside);
      hn::CompressStore(hn::Add(iota, hn::Set(di, static_cast<std::int64_t>(at))), insideI, di, keptK + kept);
      hn::CompressStore(j, insideI, di, keptJ + kept);
      for (int c = 0; c < D; ++c) hn::CompressStore(x[c], inside, d, keptX[c] + kept);
      kept += hn::CompressStore(r2, inside, d, keptR2 + kept);
    }
    for (std::size_t q = kept; q < kept + N; ++q) {  // the last vector's lanes past `kept`: particle i
      keptJ[q] = static_cast<std::int64_t>(i), keptR2[q] = 0.0;
      for (int c = 0; c < D; ++c) keptX[c][q] = 0.0;
    }
    for (std::size_t at = 0; at < kept; at += N) {
      const std::size_t m = std::min(N, kept - at);
      const auto valid = hn::FirstN(d, m);
      const auto j = hn::LoadU(di, keptJ + at);
      const V r2 = hn::LoadU(d, keptR2 + at);
      // W(r2) = norm portableExp(-r2 / h^2), as GaussianKernelValueLanes.
      const V arg = hn::Mul(hn::Neg(r2), scale);
      V W = hn::IfThenElseZero(valid, hn::Mul(w0, portableExpLanes(d, arg)));
      if (!hn::AllFalse(d, hn::And(valid, hn::Lt(arg, lowest)))) {  // beyond the lanes' exp range
        for (std::size_t q = 0; q < N; ++q) w[q] = q < m ? a.norm * portableExp(-keptR2[at + q] * a.invH2) : 0.0;
        W = hn::Load(d, w);
      }
      hn::Store(W, d, w);
      for (std::size_t q = 0; q < m; ++q) kernelValues[keptK[at + q]] = w[q];
      if (!wanted.sums) continue;
      // Lanes from m on hold the padding (particle i, W = 0) and are never summed: no masks below.
      const V mw = hn::Mul(hn::GatherIndex(d, a.m, j), W);
      hn::Store(mw, d, rhoTerm);
      if (wanted.gradient || wanted.velocityGradient) {
        const V g = hn::Mul(factor, mw);  // (-2/h^2) mw, as (-2.0 * invH2 * mw)
        V gx[D];
        for (int k = 0; k < D; ++k) gx[k] = hn::Mul(g, hn::LoadU(d, keptX[k] + at));
        if (wanted.gradient)
          for (int k = 0; k < D; ++k) hn::Store(gx[k], d, gradTerm[k]);
        if (wanted.velocityGradient) {
          const auto oj = row.offsets(j);
          for (int r = 0; r < D; ++r) {
            const V dv = hn::Sub(hn::GatherIndex(d, a.v + r, oj), vi[r]);  // v_j - v_i
            for (int c = 0; c < D; ++c) hn::Store(hn::Mul(dv, gx[c]), d, lTerm[r * D + c]);
          }
        }
      }
      for (std::size_t q = 0; q < m; ++q) {  // in list order, as densityAt
        rho += rhoTerm[q];
        if (wanted.gradient)
          for (int k = 0; k < D; ++k) gradRho[k] += gradTerm[k][q];
        if (wanted.velocityGradient)
          for (int e = 0; e < D * D; ++e) sumL[e] += lTerm[e][q];
      }
    }
  }
  sums.rho = rho;
  for (int k = 0; k < D; ++k) sums.gradRho[k] = gradRho[k];
  for (int e = 0; e < D * D; ++e) sums.sumL[e] = sumL[e];
}

void DensityRowLanes(int dimension, const DensityRowArrays& a, std::size_t i, const std::uint32_t* nbrs, std::size_t n,
                     DensityRowWanted wanted, double* kernelValues, DensityRowSums& sums) {
  if (dimension == 1) densityRowOf<1>(a, i, nbrs, n, wanted, kernelValues, sums);
  else if (dimension == 2) densityRowOf<2>(a, i, nbrs, n, wanted, kernelValues, sums);
  else densityRowOf<3>(a, i, nbrs, n, wanted, kernelValues, sums);
}

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gsph {
HWY_EXPORT(DensityRowLanes);

void densityRow(int dimension, const DensityRowArrays& a, std::size_t i, const std::uint32_t* nbrs, std::size_t n,
                DensityRowWanted wanted, double* kernelValues, DensityRowSums& sums) {
  HWY_DYNAMIC_DISPATCH(DensityRowLanes)(dimension, a, i, nbrs, n, wanted, kernelValues, sums);
}

}  // namespace gsph
#endif
