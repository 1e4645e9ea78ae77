// The selection of a row's pairs, and of a neighbour search's candidates, in SIMD lanes (see simd/pair_selection_lanes.hpp), compiled once
// per instruction set by Highway's foreach_target and chosen at run time; no FMA contraction.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/pair_selection_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>

#include "gsph/simd/pair_selection_lanes.hpp"
#include "simd/row_geometry_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <int D>
std::size_t selectRowPairsOf(const PairSelectionArrays& a, std::size_t i, const std::uint32_t* nbrs,
                             const std::uint64_t* mirror, std::size_t n, const PairSelection& out) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<std::int64_t, decltype(d)> di;
  const hn::Rebind<std::uint64_t, decltype(d)> du;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
  const std::size_t N = hn::Lanes(d);
  const RowGeometry<D, decltype(d)> row(d, a.x, i, a.box.length, a.box.periodic);
  const V rc2 = hn::Set(d, a.rc2);
  const auto self = hn::Set(di, static_cast<std::int64_t>(i));
  const auto none = hn::Set(du, ~std::uint64_t(0));  // NeighborList::kNoMirror
  const auto iota = hn::Iota(di, 0);
  alignas(64) std::uint64_t mTail[kMax];
  std::size_t selected = 0;
  for (std::size_t at = 0; at < n; at += N) {
    const std::size_t m = std::min(N, n - at);
    // Lanes beyond the row: particle i (its entries have mirrors), masked off.
    const auto j = loadRowIndices(d, nbrs, at, m, i);
    hn::Vec<decltype(du)> mir;
    if (m == N) {
      mir = hn::LoadU(du, mirror + at);
    } else {
      for (std::size_t q = 0; q < N; ++q) mTail[q] = q < m ? mirror[at + q] : 0;
      mir = hn::Load(du, mTail);
    }
    const auto fromThisRow = hn::And(hn::FirstN(d, m), hn::RebindMask(d, hn::Or(hn::Not(hn::Lt(j, self)),
                                                                                 hn::RebindMask(di, hn::Eq(mir, none)))));
    if (hn::AllFalse(d, fromThisRow)) continue;  // written from the other rows
    V x[D];
    const V r2 = row.displacement(d, row.offsets(j), x);
    const auto keep = hn::And(fromThisRow, hn::Not(hn::Gt(r2, rc2)));
    const auto lowerFirst = hn::RebindMask(d, hn::Lt(self, j));
    hn::CompressStore(hn::Add(iota, hn::Set(di, static_cast<std::int64_t>(at))), hn::RebindMask(di, keep), di,
                      out.k + selected);
    for (int c = 0; c < D; ++c)
      hn::CompressStore(hn::IfThenElse(lowerFirst, x[c], hn::Neg(x[c])), keep, d, out.x[c] + selected);
    selected += hn::CompressStore(r2, keep, d, out.r2 + selected);
  }
  return selected;
}

template <int D>
std::size_t candidatesWithinOf(const PairSelectionArrays& a, std::size_t i, const std::uint32_t* candidates,
                               const CandidatePositions& xc, std::size_t n, std::int64_t* out) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<std::int64_t, decltype(d)> di;
  using V = hn::Vec<decltype(d)>;
  const std::size_t N = hn::Lanes(d);
  const RowGeometry<D, decltype(d)> row(d, a.x, i, a.box.length, a.box.periodic);
  const V rc2 = hn::Set(d, a.rc2);
  const auto self = hn::Set(di, static_cast<std::int64_t>(i));
  std::size_t found = 0;
  for (std::size_t at = 0; at < n; at += N) {
    const std::size_t m = std::min(N, n - at);
    const auto j = loadRowIndices(d, candidates, at, m, i);  // padded with particle i, never selected
    V x[D];
    const V r2 = row.displacementOf(d, xc.x, at, x);  // lanes past n: padding, masked by j = i
    const auto within = hn::And(hn::RebindMask(di, hn::Le(r2, rc2)), hn::Not(hn::Eq(j, self)));  // as the scalar <=, NaN too
    found += hn::CompressStore(j, within, di, out + found);
  }
  return found;
}

std::size_t CandidatesWithinLanes(int dimension, const PairSelectionArrays& a, std::size_t i,
                                  const std::uint32_t* candidates, const CandidatePositions& xc, std::size_t n,
                                  std::int64_t* out) {
  if (dimension == 1) return candidatesWithinOf<1>(a, i, candidates, xc, n, out);
  if (dimension == 2) return candidatesWithinOf<2>(a, i, candidates, xc, n, out);
  return candidatesWithinOf<3>(a, i, candidates, xc, n, out);
}

std::size_t SelectRowPairsLanes(int dimension, const PairSelectionArrays& a, std::size_t i, const std::uint32_t* nbrs,
                                const std::uint64_t* mirror, std::size_t n, const PairSelection& out) {
  if (dimension == 1) return selectRowPairsOf<1>(a, i, nbrs, mirror, n, out);
  if (dimension == 2) return selectRowPairsOf<2>(a, i, nbrs, mirror, n, out);
  return selectRowPairsOf<3>(a, i, nbrs, mirror, n, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gsph {
HWY_EXPORT(SelectRowPairsLanes);
HWY_EXPORT(CandidatesWithinLanes);

std::size_t candidatesWithin(int dimension, const PairSelectionArrays& a, std::size_t i, const std::uint32_t* candidates,
                             const CandidatePositions& xc, std::size_t n, std::int64_t* out) {
  return HWY_DYNAMIC_DISPATCH(CandidatesWithinLanes)(dimension, a, i, candidates, xc, n, out);
}

std::size_t selectRowPairs(int dimension, const PairSelectionArrays& a, std::size_t i, const std::uint32_t* nbrs,
                           const std::uint64_t* mirror, std::size_t n, const PairSelection& out) {
  return HWY_DYNAMIC_DISPATCH(SelectRowPairsLanes)(dimension, a, i, nbrs, mirror, n, out);
}

}  // namespace gsph
#endif
