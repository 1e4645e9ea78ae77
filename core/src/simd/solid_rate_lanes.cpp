// The corrected solid gradient's pair sums in SIMD lanes (see simd/solid_rate_lanes.hpp), compiled
// once per instruction set by Highway's foreach_target and chosen at run time. The kSolidLanes
// partial sums are one AVX-512 vector, two AVX2 or four SSE vectors; IEEE add and mul, compiled
// without FMA contraction, so every target gives the same bits.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/solid_rate_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <cstring>

#include "gsph/simd/solid_rate_lanes.hpp"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <int D, int NC, bool withRho>
void accumulate(const SolidRateBatch& B, std::size_t n, double invH, SolidRateLaneSums& S) {
  constexpr BasisMonomials<D, NC> mono;
  constexpr int NP = NC * (NC + 1) / 2;
  const hn::CappedTag<double, kSolidLanes> d;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t N = hn::MaxLanes(d);
  const V h1 = hn::Set(d, invH);
  // Lanes [at, at + N) of the kSolidLanes partial sums, over the whole batch: pair k goes to the
  // partial sum k mod kSolidLanes whatever N is.
  for (std::size_t at = 0; at < kSolidLanes; at += N) {
    V M[NP], Y[D][NC], Yrho[NC];
    for (int q = 0; q < NP; ++q) M[q] = hn::Load(d, S.moments[q] + at);
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < NC; ++c) Y[a][c] = hn::Load(d, S.Y[a][c] + at);
    if constexpr (withRho)
      for (int c = 0; c < NC; ++c) Yrho[c] = hn::Load(d, S.Yrho[c] + at);
    V div = hn::Load(d, S.div + at);
    for (std::size_t base = 0; base < n; base += kSolidLanes) {
      const std::size_t e = base + at;
      V x[D], r[D], dv[D], phi[NC], wphi[NC];
      for (int a = 0; a < D; ++a) {
        x[a] = hn::Load(d, B.x[a] + e);
        r[a] = hn::Neg(x[a]);
        dv[a] = hn::Load(d, B.dv[a] + e);
      }
      for (int c = 0; c < NC; ++c)
        phi[c] = mono.second[c] < 0 ? hn::Mul(r[mono.first[c]], h1)
                                    : hn::Mul(hn::Mul(hn::Mul(r[mono.first[c]], r[mono.second[c]]), h1), h1);
      const V w = hn::Load(d, B.weight + e);
      for (int c = 0; c < NC; ++c) wphi[c] = hn::Mul(w, phi[c]);
      int q = 0;
      for (int a = 0; a < NC; ++a)
        for (int c = a; c < NC; ++c, ++q) M[q] = hn::Add(M[q], hn::Mul(wphi[a], phi[c]));
      for (int a = 0; a < D; ++a)
        for (int c = 0; c < NC; ++c) Y[a][c] = hn::Add(Y[a][c], hn::Mul(dv[a], wphi[c]));
      if constexpr (withRho) {
        const V dr = hn::Load(d, B.rhoDiff + e);
        for (int c = 0; c < NC; ++c) Yrho[c] = hn::Add(Yrho[c], hn::Mul(dr, wphi[c]));
      }
      V dot = hn::Mul(dv[0], x[0]);
      for (int a = 1; a < D; ++a) dot = hn::Add(dot, hn::Mul(dv[a], x[a]));
      div = hn::Add(div, hn::Mul(hn::Load(d, B.divWeight + e), dot));
    }
    for (int q = 0; q < NP; ++q) hn::Store(M[q], d, S.moments[q] + at);
    for (int a = 0; a < D; ++a)
      for (int c = 0; c < NC; ++c) hn::Store(Y[a][c], d, S.Y[a][c] + at);
    if constexpr (withRho)
      for (int c = 0; c < NC; ++c) hn::Store(Yrho[c], d, S.Yrho[c] + at);
    hn::Store(div, d, S.div + at);
  }
}

template <int D, int NC>
void accumulateFor(const SolidRateBatch& B, std::size_t n, double invH, bool withRho, SolidRateLaneSums& S) {
  if (withRho)
    accumulate<D, NC, true>(B, n, invH, S);
  else
    accumulate<D, NC, false>(B, n, invH, S);
}

void AccumulateSolidRateLanes(const SolidRateBatch& B, std::size_t n, int dimension, int columns, double invH,
                              bool withRho, SolidRateLaneSums& S) {
  if (dimension == 2 && columns == 3) return accumulateFor<2, 3>(B, n, invH, withRho, S);
  if (dimension == 2 && columns == 5) return accumulateFor<2, 5>(B, n, invH, withRho, S);
  if (dimension == 3 && columns == 6) return accumulateFor<3, 6>(B, n, invH, withRho, S);
  if (dimension == 3 && columns == 9) return accumulateFor<3, 9>(B, n, invH, withRho, S);
}

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gsph {
HWY_EXPORT(AccumulateSolidRateLanes);

void clearSolidRateSums(SolidRateLaneSums& sums) { std::memset(&sums, 0, sizeof sums); }

void clearSolidRateSums(SolidRateLaneSums& sums, int dimension, int columns) {
  std::memset(sums.moments, 0, sizeof sums.moments[0] * static_cast<std::size_t>(columns * (columns + 1) / 2));
  for (int a = 0; a < dimension; ++a) std::memset(sums.Y[a], 0, sizeof sums.Y[a][0] * static_cast<std::size_t>(columns));
  std::memset(sums.Yrho, 0, sizeof sums.Yrho[0] * static_cast<std::size_t>(columns));
  std::memset(sums.div, 0, sizeof sums.div);
}

void accumulateSolidRateBatch(SolidRateBatch& batch, int dimension, int columns, double invH, bool withDensityGradient,
                              SolidRateLaneSums& sums) {
  const std::size_t n = batch.size;
  if (n == 0) return;
  const std::size_t padded = (n + kSolidLanes - 1) / kSolidLanes * kSolidLanes;
  for (std::size_t q = n; q < padded; ++q) {  // zero weights: the padding adds exact zeros
    for (int a = 0; a < 3; ++a) batch.x[a][q] = batch.dv[a][q] = 0.0;
    batch.weight[q] = batch.divWeight[q] = batch.rhoDiff[q] = 0.0;
  }
  HWY_DYNAMIC_DISPATCH(AccumulateSolidRateLanes)(batch, padded, dimension, columns, invH, withDensityGradient,
                                                 sums);
  batch.size = 0;
}

}  // namespace gsph
#endif
