// The fluid gather's per-entry terms in SIMD lanes (see simd/fluid_gather_lanes.hpp), compiled
// once per instruction set by Highway's foreach_target and chosen at run time; no FMA
// contraction, so each lane rounds as the scalar loop does.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/fluid_gather_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <limits>

#include "gsph/simd/fluid_gather_lanes.hpp"
#include "simd/row_geometry_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <int D>
void gatherRow(const FluidGatherArrays& a, std::size_t i, const std::uint32_t* nbrs, std::size_t n, std::size_t first,
               FluidGatherRowSums& out) {
  const hn::ScalableTag<double> d;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
  const std::size_t N = hn::Lanes(d);
  const double* c = a.pairScalar + first;
  const double* w = a.kernelValues + first;
  const RowGeometry<D, decltype(d)> row(d, a.x, i, a.box.length, a.box.periodic);
  V vi[D];
  for (int k = 0; k < D; ++k) vi[k] = hn::Set(d, a.v[D * i + k]);
  const V rc2 = hn::Set(d, a.rc2), cutW2 = hn::Set(d, a.kernelCutoff2), gf = hn::Set(d, a.gradientFactor);
  const V infinity = hn::Set(d, std::numeric_limits<double>::infinity());
  V minR2 = infinity;
  alignas(64) double cTail[kMax], wTail[kMax], term[D + 1][kMax];
  double acc[D], div = 0.0;
  for (int k = 0; k < D; ++k) acc[k] = 0.0;
  std::uint64_t pairs = 0;
  for (std::size_t at = 0; at < n; at += N) {
    const std::size_t m = std::min(N, n - at);
    const auto j = loadRowIndices(d, nbrs, at, m, i);  // lanes beyond the row: particle i, masked off
    V ce, we;
    if (m == N) {
      ce = hn::LoadU(d, c + at), we = hn::LoadU(d, w + at);
    } else {  // the row's last vector: from padded copies, never past the arrays' end
      for (std::size_t q = 0; q < N; ++q) cTail[q] = q < m ? c[at + q] : 0.0, wTail[q] = q < m ? w[at + q] : 0.0;
      ce = hn::Load(d, cTail), we = hn::Load(d, wTail);
    }
    const auto oj = row.offsets(j);
    V x[D];
    const V r2 = row.displacement(d, oj, x);
    const auto inside = hn::And(hn::FirstN(d, m), hn::Not(hn::Gt(r2, rc2)));
    const auto inKernel = hn::And(inside, hn::Not(hn::Gt(r2, cutW2)));
    const V mj = hn::GatherIndex(d, a.m, j), rhoj = hn::GatherIndex(d, a.rho, j);
    V dot = hn::Zero(d);
    for (int k = 0; k < D; ++k) {
      hn::Store(hn::IfThenElseZero(inside, hn::Mul(mj, hn::Mul(ce, x[k]))), d, term[k]);  // m_j (c x_ij)
      const V p = hn::Mul(hn::Sub(hn::GatherIndex(d, a.v + k, oj), vi[k]), x[k]);        // (v_j - v_i) . x_ij
      dot = k == 0 ? p : hn::Add(dot, p);  // left to right, as Eigen's dot
    }
    hn::Store(hn::IfThenElseZero(inKernel, hn::Mul(hn::Mul(hn::Div(mj, rhoj), hn::Mul(gf, we)), dot)), d, term[D]);
    minR2 = hn::Min(minR2, hn::IfThenElse(inside, r2, infinity));
    pairs += hn::CountTrue(d, inside);
    for (std::size_t q = 0; q < m; ++q) {  // in list order, as the scalar gather
      for (int k = 0; k < D; ++k) acc[k] += term[k][q];
      div += term[D][q];
    }
  }
  alignas(64) double lanes[kMax];
  hn::Store(minR2, d, lanes);
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t q = 0; q < N; ++q) smallest = std::min(smallest, lanes[q]);
  for (int k = 0; k < D; ++k) out.acc[k] = acc[k];
  out.div = div;
  out.minR2 = smallest;
  out.pairs = pairs;
}

void GatherFluidRowLanes(int dimension, const FluidGatherArrays& a, std::size_t i, const std::uint32_t* nbrs,
                         std::size_t n, std::size_t first, FluidGatherRowSums& out) {
  if (dimension == 1) gatherRow<1>(a, i, nbrs, n, first, out);
  else if (dimension == 2) gatherRow<2>(a, i, nbrs, n, first, out);
  else gatherRow<3>(a, i, nbrs, n, first, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gsph {
HWY_EXPORT(GatherFluidRowLanes);

void gatherFluidRow(int dimension, const FluidGatherArrays& a, std::size_t i, const std::uint32_t* nbrs,
                    std::size_t n, std::size_t first, FluidGatherRowSums& out) {
  HWY_DYNAMIC_DISPATCH(GatherFluidRowLanes)(dimension, a, i, nbrs, n, first, out);
}

}  // namespace gsph
#endif
