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

template <int D>
void densityRowOf(const DensityRowArrays& a, std::size_t i, const std::uint32_t* nbrs, std::size_t n,
                  DensityRowWanted wanted, double* kernelValues, DensityRowSums& sums) {
  const hn::ScalableTag<double> d;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
  const std::size_t N = hn::Lanes(d);
  const RowGeometry<D, decltype(d)> row(d, a.x, i, a.box.length, a.box.periodic);
  V vi[D];
  for (int k = 0; k < D; ++k) vi[k] = hn::Set(d, a.v[D * i + k]);
  const V cut = hn::Set(d, a.cutoff2), scale = hn::Set(d, a.invH2), w0 = hn::Set(d, a.norm);
  const V lowest = hn::Set(d, PortableExpConstants::kMin), factor = hn::Set(d, -2.0 * a.invH2);
  alignas(64) double w[kMax], r2s[kMax], rhoTerm[kMax], gradTerm[D][kMax] = {}, lTerm[D * D][kMax] = {};
  // The sums in locals (in the caller's struct they would go through memory at every add).
  double rho = sums.rho, gradRho[D], sumL[D * D];
  for (int k = 0; k < D; ++k) gradRho[k] = sums.gradRho[k];
  for (int e = 0; e < D * D; ++e) sumL[e] = sums.sumL[e];
  for (std::size_t at = 0; at < n; at += N) {
    const std::size_t m = std::min(N, n - at);
    const auto j = loadRowIndices(d, nbrs, at, m, i);  // lanes beyond the row: particle i, masked off
    const auto oj = row.offsets(j);
    V x[D];
    const V r2 = row.displacement(d, oj, x);
    // W(r2) = r2 > cutoff2 ? 0 : norm portableExp(-r2 / h^2), as GaussianKernelValueLanes.
    const auto inside = hn::Not(hn::Gt(r2, cut));
    const V arg = hn::Mul(hn::Neg(r2), scale);
    V W = hn::IfThenElseZero(inside, hn::Mul(w0, portableExpLanes(d, arg)));
    if (!hn::AllFalse(d, hn::And(inside, hn::Lt(arg, lowest)))) {  // beyond the lanes' exp range
      hn::Store(r2, d, r2s);
      for (std::size_t q = 0; q < N; ++q) w[q] = r2s[q] > a.cutoff2 ? 0.0 : a.norm * portableExp(-r2s[q] * a.invH2);
      W = hn::Load(d, w);
    }
    if (m == N) {
      hn::StoreU(W, d, kernelValues + at);
    } else {
      hn::Store(W, d, w);
      for (std::size_t q = 0; q < m; ++q) kernelValues[at + q] = w[q];
    }
    if (!wanted.sums) continue;
    const auto counted = hn::And(hn::FirstN(d, m), inside);
    const V mw = hn::IfThenElseZero(counted, hn::Mul(hn::GatherIndex(d, a.m, j), W));
    hn::Store(mw, d, rhoTerm);
    if (wanted.gradient || wanted.velocityGradient) {
      const V g = hn::Mul(factor, mw);  // (-2/h^2) mw, as (-2.0 * invH2 * mw)
      V gx[D];
      for (int k = 0; k < D; ++k) gx[k] = hn::IfThenElseZero(counted, hn::Mul(g, x[k]));
      if (wanted.gradient)
        for (int k = 0; k < D; ++k) hn::Store(gx[k], d, gradTerm[k]);
      if (wanted.velocityGradient)
        for (int r = 0; r < D; ++r) {
          const V dv = hn::Sub(hn::GatherIndex(d, a.v + r, oj), vi[r]);  // v_j - v_i
          for (int c = 0; c < D; ++c) hn::Store(hn::IfThenElseZero(counted, hn::Mul(dv, gx[c])), d, lTerm[r * D + c]);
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
