// portableExp (kernel/portable_exp.hpp) in Highway lanes, operation by operation, for arguments
// within [kMin, kMax] (callers finish the others by the scalar function). Included by the SIMD
// sources once per target, after hwy/highway.h (Highway's -inl.h convention).
#if defined(GSPH_SIMD_PORTABLE_EXP_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef GSPH_SIMD_PORTABLE_EXP_LANES_INL_H_
#undef GSPH_SIMD_PORTABLE_EXP_LANES_INL_H_
#else
#define GSPH_SIMD_PORTABLE_EXP_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include "gsph/kernel/portable_exp.hpp"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {

template <class Tag, class V = hwy::HWY_NAMESPACE::Vec<Tag>>
HWY_INLINE V portableExpLanes(Tag d, V x) {
  namespace hn = hwy::HWY_NAMESPACE;
  using C = PortableExpConstants;
  const V shifter = hn::Set(d, C::kShifter);
  const V t = hn::Add(hn::Mul(x, hn::Set(d, C::kLog2e)), shifter);
  const V n = hn::Sub(t, shifter);
  const V r = hn::Sub(hn::Sub(x, hn::Mul(n, hn::Set(d, C::kLn2Hi))), hn::Mul(n, hn::Set(d, C::kLn2Lo)));
  const V r2 = hn::Mul(r, r), r4 = hn::Mul(r2, r2), r8 = hn::Mul(r4, r4);
  const auto pair = [&](int k) { return hn::Add(hn::Set(d, C::kTaylor[k]), hn::Mul(hn::Set(d, C::kTaylor[k + 1]), r)); };
  const V e0 = pair(2), e1 = pair(4), e2 = pair(6), e3 = pair(8), e4 = pair(10), e5 = pair(12);
  const V E = hn::Add(hn::Add(hn::Add(e0, hn::Mul(e1, r2)), hn::Mul(hn::Add(e2, hn::Mul(e3, r2)), r4)),
                      hn::Mul(hn::Add(e4, hn::Mul(e5, r2)), r8));
  const V p = hn::Add(hn::Set(d, 1.0), hn::Add(r, hn::Mul(r2, E)));
  const hn::RebindToSigned<Tag> di;
  const auto ni = hn::Sub(hn::BitCast(di, t), hn::BitCast(di, shifter));
  return hn::Mul(p, hn::BitCast(d, hn::ShiftLeft<52>(hn::Add(ni, hn::Set(di, 1023)))));
}

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#endif  // GSPH_SIMD_PORTABLE_EXP_LANES_INL_H_
