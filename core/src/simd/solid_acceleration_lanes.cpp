// The corrected Godunov solid acceleration's pair sums in SIMD lanes (see
// simd/solid_acceleration_lanes.hpp), compiled once per instruction set by Highway's
// foreach_target and chosen at run time; kSolidLanes partial sums as in simd/solid_rate_lanes.cpp,
// IEEE add, mul, div and sqrt without FMA contraction, so every target gives the same bits.
// The damping lines follow shearDampingAcceleration (schemes/pair_forces.hpp).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/solid_acceleration_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <cstring>

#include "gsph/simd/solid_acceleration_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <int D, int NC, bool damping>
void accumulate(const SolidAccelerationBatch& B, std::size_t n, const SolidAccelerationRow& row,
                SolidAccelerationLaneSums& S) {
  constexpr BasisMonomials<D, NC> mono;
  const hn::CappedTag<double, kSolidLanes> d;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t N = hn::MaxLanes(d);
  const V invH = hn::Set(d, row.invH), Pi = hn::Set(d, row.pressure), half = hn::Set(d, 0.5);
  const V rhoI = hn::Set(d, row.rho), G = hn::Set(d, row.shearModulus), minusAlpha = hn::Set(d, -row.shearDamping);
  V Li[D][D];
  for (int a = 0; a < D; ++a)
    for (int b = 0; b < D; ++b) Li[a][b] = hn::Set(d, row.gradVel[a * D + b]);
  for (std::size_t at = 0; at < kSolidLanes; at += N) {
    V own[NC], nb[D], pr[D], dm[D];
    for (int c = 0; c < NC; ++c) own[c] = hn::Load(d, S.own[c] + at);
    for (int a = 0; a < D; ++a) {
      nb[a] = hn::Load(d, S.neighbour[a] + at);
      pr[a] = hn::Load(d, S.pressure[a] + at);
      dm[a] = hn::Load(d, S.damping[a] + at);
    }
    for (std::size_t base = 0; base < n; base += kSolidLanes) {
      const std::size_t e = base + at;
      V x[D], r[D], phi[NC];
      for (int a = 0; a < D; ++a) x[a] = hn::Load(d, B.x[a] + e), r[a] = hn::Neg(x[a]);
      for (int c = 0; c < NC; ++c)
        phi[c] = mono.second[c] < 0 ? hn::Mul(r[mono.first[c]], invH)
                                    : hn::Mul(hn::Mul(hn::Mul(r[mono.first[c]], r[mono.second[c]]), invH), invH);
      const V m = hn::Load(d, B.mass + e), F = hn::Load(d, B.gradientFactor + e);
      const V w = hn::Mul(hn::Neg(m), F);
      for (int c = 0; c < NC; ++c) own[c] = hn::Add(own[c], hn::Mul(w, phi[c]));
      for (int a = 0; a < D; ++a) {
        V bphi = hn::Mul(hn::Load(d, B.factor[a] + e), phi[0]);
        for (int c = 1; c < NC; ++c) bphi = hn::Add(bphi, hn::Mul(hn::Load(d, B.factor[a + D * c] + e), phi[c]));
        nb[a] = hn::Add(nb[a], hn::Mul(w, bphi));
      }
      const V Pj = hn::Load(d, B.pressure + e), Ps = hn::Load(d, B.Pstar + e);
      const V pc = hn::Mul(m, hn::Mul(hn::Sub(hn::Add(Pi, Pj), hn::Add(Ps, Ps)), F));
      for (int a = 0; a < D; ++a) pr[a] = hn::Add(pr[a], hn::Mul(pc, x[a]));
      if constexpr (damping) {
        const V r2 = hn::Load(d, B.r2 + e);
        V dv[D];
        for (int a = 0; a < D; ++a) {
          V t[D];
          for (int b = 0; b < D; ++b) t[b] = hn::Mul(hn::Add(Li[a][b], hn::Load(d, B.gradVel[a * D + b] + e)), x[b]);
          // Eigen's 3 x 3 product sums the third row as t0 + (t1 + t2), the others in order.
          V Lx = t[0];
          if (D == 3 && a == 2)
            Lx = hn::Add(t[0], hn::Add(t[1], t[2]));
          else
            for (int b = 1; b < D; ++b) Lx = hn::Add(Lx, t[b]);
          dv[a] = hn::Add(hn::Load(d, B.dv[a] + e), hn::Mul(half, Lx));
        }
        V dot = hn::Mul(dv[0], x[0]);
        for (int a = 1; a < D; ++a) dot = hn::Add(dot, hn::Mul(dv[a], x[a]));
        const V t = hn::Div(dot, r2);
        for (int a = 0; a < D; ++a) dv[a] = hn::Sub(dv[a], hn::Mul(t, x[a]));
        const V rhoBar = hn::Mul(half, hn::Add(rhoI, hn::Load(d, B.rho + e)));
        const V cT = hn::Sqrt(hn::Div(G, rhoBar));
        const V s = hn::Mul(hn::Mul(hn::Mul(hn::Mul(minusAlpha, rhoBar), cT), hn::Sqrt(r2)), F);
        // r2 = 0 (coincident particles): no damping, as in the scalar function.
        const auto apart = hn::Gt(r2, hn::Zero(d));
        for (int a = 0; a < D; ++a) dm[a] = hn::Add(dm[a], hn::IfThenElseZero(apart, hn::Mul(m, hn::Mul(s, dv[a]))));
      }
    }
    for (int c = 0; c < NC; ++c) hn::Store(own[c], d, S.own[c] + at);
    for (int a = 0; a < D; ++a) {
      hn::Store(nb[a], d, S.neighbour[a] + at);
      hn::Store(pr[a], d, S.pressure[a] + at);
      hn::Store(dm[a], d, S.damping[a] + at);
    }
  }
}

template <int D, int NC>
void accumulateFor(const SolidAccelerationBatch& B, std::size_t n, const SolidAccelerationRow& row,
                   SolidAccelerationLaneSums& S) {
  if (row.shearDamping > 0.0)
    accumulate<D, NC, true>(B, n, row, S);
  else
    accumulate<D, NC, false>(B, n, row, S);
}

void AccumulateSolidAccelerationLanes(const SolidAccelerationBatch& B, std::size_t n, int dimension, int columns,
                                      const SolidAccelerationRow& row, SolidAccelerationLaneSums& S) {
  if (dimension == 2 && columns == 3) return accumulateFor<2, 3>(B, n, row, S);
  if (dimension == 2 && columns == 5) return accumulateFor<2, 5>(B, n, row, S);
  if (dimension == 3 && columns == 6) return accumulateFor<3, 6>(B, n, row, S);
  if (dimension == 3 && columns == 9) return accumulateFor<3, 9>(B, n, row, S);
}

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gsph {
HWY_EXPORT(AccumulateSolidAccelerationLanes);

void clearSolidAccelerationSums(SolidAccelerationLaneSums& sums) { std::memset(&sums, 0, sizeof sums); }

void clearSolidAccelerationSums(SolidAccelerationLaneSums& sums, int dimension, int columns) {
  for (int c = 0; c < columns; ++c) std::memset(sums.own[c], 0, sizeof sums.own[c]);
  for (int a = 0; a < dimension; ++a) {
    std::memset(sums.neighbour[a], 0, sizeof sums.neighbour[a]);
    std::memset(sums.pressure[a], 0, sizeof sums.pressure[a]);
    std::memset(sums.damping[a], 0, sizeof sums.damping[a]);
  }
}

void accumulateSolidAccelerationBatch(SolidAccelerationBatch& batch, int dimension, int columns,
                                      const SolidAccelerationRow& row, SolidAccelerationLaneSums& sums) {
  const std::size_t n = batch.size;
  if (n == 0) return;
  const std::size_t padded = (n + kSolidLanes - 1) / kSolidLanes * kSolidLanes;
  for (std::size_t q = n; q < padded; ++q) {  // zero masses and factors, r2 = 1: exact zeros added
    for (int a = 0; a < 3; ++a) batch.x[a][q] = batch.dv[a][q] = 0.0;
    for (auto& g : batch.gradVel) g[q] = 0.0;
    for (int k = 0; k < dimension * columns; ++k) batch.factor[k][q] = 0.0;
    batch.r2[q] = 1.0, batch.mass[q] = 0.0, batch.rho[q] = 1.0;
    batch.pressure[q] = batch.Pstar[q] = batch.gradientFactor[q] = 0.0;
  }
  HWY_DYNAMIC_DISPATCH(AccumulateSolidAccelerationLanes)(batch, padded, dimension, columns, row, sums);
  batch.size = 0;
}

}  // namespace gsph
#endif
