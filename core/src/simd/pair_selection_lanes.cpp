// The selection of a row's pairs, and of a neighbour search's candidates, in SIMD lanes (see simd/pair_selection_lanes.hpp), compiled once
// per instruction set by Highway's foreach_target and chosen at run time; no FMA contraction.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/pair_selection_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>

#include "gsph/simd/pair_selection_lanes.hpp"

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
  const hn::Rebind<std::int32_t, decltype(d)> d32;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
  const std::size_t N = hn::Lanes(d);
  V xi[D], length[D], half[D], minusHalf[D];
  for (int c = 0; c < D; ++c) {
    xi[c] = hn::Set(d, a.x[D * i + c]);
    length[c] = hn::Set(d, a.length[c]);
    const double h = 0.5 * a.length[c];  // Box::component's half length
    half[c] = hn::Set(d, h), minusHalf[c] = hn::Set(d, -h);
  }
  const V rc2 = hn::Set(d, a.rc2);
  const auto self = hn::Set(di, static_cast<std::int64_t>(i));
  const auto none = hn::Set(du, ~std::uint64_t(0));  // NeighborList::kNoMirror
  const auto iota = hn::Iota(di, 0);
  alignas(64) std::int32_t jTail[kMax];
  alignas(64) std::uint64_t mTail[kMax];
  std::size_t selected = 0;
  for (std::size_t at = 0; at < n; at += N) {
    const std::size_t m = std::min(N, n - at);
    hn::Vec<decltype(di)> j;
    hn::Vec<decltype(du)> mir;
    if (m == N) {  // as vectors (lane by lane through memory, the loads would stall)
      j = hn::PromoteTo(di, hn::LoadU(d32, reinterpret_cast<const std::int32_t*>(nbrs + at)));
      mir = hn::LoadU(du, mirror + at);
    } else {  // the row's last vector, padded with particle i (its entries have mirrors) and masked off
      for (std::size_t q = 0; q < N; ++q) {
        jTail[q] = static_cast<std::int32_t>(q < m ? nbrs[at + q] : i);
        mTail[q] = q < m ? mirror[at + q] : 0;
      }
      j = hn::PromoteTo(di, hn::Load(d32, jTail));
      mir = hn::Load(du, mTail);
    }
    const auto fromThisRow = hn::And(hn::FirstN(d, m), hn::RebindMask(d, hn::Or(hn::Not(hn::Lt(j, self)),
                                                                                 hn::RebindMask(di, hn::Eq(mir, none)))));
    if (hn::AllFalse(d, fromThisRow)) continue;  // written from the other rows
    const auto oj = D == 1 ? j : (D == 2 ? hn::Add(j, j) : hn::Add(hn::Add(j, j), j));  // D j
    V x[D];
    for (int c = 0; c < D; ++c) {
      const V dx = hn::Sub(xi[c], hn::GatherIndex(d, a.x + c, oj));
      x[c] = a.periodic[c] ? hn::IfThenElse(hn::Gt(dx, half[c]), hn::Sub(dx, length[c]),
                                            hn::IfThenElse(hn::Lt(dx, minusHalf[c]), hn::Add(dx, length[c]), dx))
                           : dx;
    }
    V r2 = hn::Mul(x[0], x[0]);
    for (int c = 1; c < D; ++c) r2 = hn::Add(r2, hn::Mul(x[c], x[c]));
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
std::size_t candidatesWithinOf(const PairSelectionArrays& a, std::size_t i, const std::uint32_t* candidates, std::size_t n,
                               std::int64_t* out) {
  const hn::ScalableTag<double> d;
  const hn::Rebind<std::int64_t, decltype(d)> di;
  const hn::Rebind<std::int32_t, decltype(d)> d32;
  using V = hn::Vec<decltype(d)>;
  constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(double);
  const std::size_t N = hn::Lanes(d);
  V xi[D], length[D], half[D], minusHalf[D];
  for (int c = 0; c < D; ++c) {
    xi[c] = hn::Set(d, a.x[D * i + c]);
    length[c] = hn::Set(d, a.length[c]);
    const double h = 0.5 * a.length[c];  // Box::component's half length
    half[c] = hn::Set(d, h), minusHalf[c] = hn::Set(d, -h);
  }
  const V rc2 = hn::Set(d, a.rc2);
  const auto self = hn::Set(di, static_cast<std::int64_t>(i));
  alignas(64) std::int32_t jTail[kMax];
  std::size_t found = 0;
  for (std::size_t at = 0; at < n; at += N) {
    const std::size_t m = std::min(N, n - at);
    hn::Vec<decltype(di)> j;
    if (m == N) {
      j = hn::PromoteTo(di, hn::LoadU(d32, reinterpret_cast<const std::int32_t*>(candidates + at)));
    } else {  // the last vector, padded with particle i (never selected)
      for (std::size_t q = 0; q < N; ++q) jTail[q] = static_cast<std::int32_t>(q < m ? candidates[at + q] : i);
      j = hn::PromoteTo(di, hn::Load(d32, jTail));
    }
    const auto oj = D == 1 ? j : (D == 2 ? hn::Add(j, j) : hn::Add(hn::Add(j, j), j));  // D j
    V x[D];
    for (int c = 0; c < D; ++c) {
      const V dx = hn::Sub(xi[c], hn::GatherIndex(d, a.x + c, oj));
      x[c] = a.periodic[c] ? hn::IfThenElse(hn::Gt(dx, half[c]), hn::Sub(dx, length[c]),
                                            hn::IfThenElse(hn::Lt(dx, minusHalf[c]), hn::Add(dx, length[c]), dx))
                           : dx;
    }
    V r2 = hn::Mul(x[0], x[0]);
    for (int c = 1; c < D; ++c) r2 = hn::Add(r2, hn::Mul(x[c], x[c]));
    const auto within = hn::And(hn::RebindMask(di, hn::Not(hn::Gt(r2, rc2))), hn::Not(hn::Eq(j, self)));
    found += hn::CompressStore(j, within, di, out + found);
  }
  return found;
}

std::size_t CandidatesWithinLanes(int dimension, const PairSelectionArrays& a, std::size_t i,
                                  const std::uint32_t* candidates, std::size_t n, std::int64_t* out) {
  if (dimension == 1) return candidatesWithinOf<1>(a, i, candidates, n, out);
  if (dimension == 2) return candidatesWithinOf<2>(a, i, candidates, n, out);
  return candidatesWithinOf<3>(a, i, candidates, n, out);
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
                             std::size_t n, std::int64_t* out) {
  return HWY_DYNAMIC_DISPATCH(CandidatesWithinLanes)(dimension, a, i, candidates, n, out);
}

std::size_t selectRowPairs(int dimension, const PairSelectionArrays& a, std::size_t i, const std::uint32_t* nbrs,
                           const std::uint64_t* mirror, std::size_t n, const PairSelection& out) {
  return HWY_DYNAMIC_DISPATCH(SelectRowPairsLanes)(dimension, a, i, nbrs, mirror, n, out);
}

}  // namespace gsph
#endif
