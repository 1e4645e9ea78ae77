// The kernel's values in SIMD lanes (see simd/kernel_value_lanes.hpp), compiled once per
// instruction set by Highway's foreach_target and chosen at run time; no FMA contraction.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/kernel_value_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "gsph/kernel/portable_exp.hpp"
#include "gsph/simd/kernel_value_lanes.hpp"
#include "simd/portable_exp_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// GaussianKernel::W(r2) = r2 > cutoff2 ? 0 : norm portableExp(-r2 invH2).
inline double scalarKernelValue(double r2, double cutoff2, double invH2, double norm) {
  return r2 > cutoff2 ? 0.0 : norm * portableExp(-r2 * invH2);
}

void GaussianKernelValueLanes(const double* r2, std::size_t n, double cutoff2, double invH2, double norm,
                              double* out) {
  const hn::ScalableTag<double> d;
  const std::size_t N = hn::Lanes(d);
  const auto cut = hn::Set(d, cutoff2), scale = hn::Set(d, invH2), w0 = hn::Set(d, norm);
  const auto lowest = hn::Set(d, PortableExpConstants::kMin);
  // Lanes [at, at + m) of out from r2 (m <= N: the row's last vector, from a padded copy).
  auto lanes = [&](const double* q, double* w, std::size_t at, std::size_t m) {
    const auto q2 = hn::LoadU(d, q);
    const auto arg = hn::Mul(hn::Neg(q2), scale);
    const auto inside = hn::Not(hn::Gt(q2, cut));
    hn::StoreU(hn::IfThenElseZero(inside, hn::Mul(w0, portableExpLanes(d, arg))), d, w);
    if (!hn::AllFalse(d, hn::And(inside, hn::Lt(arg, lowest))))  // beyond the lanes' range: as the scalar W
      for (std::size_t k = 0; k < m; ++k) w[k] = scalarKernelValue(r2[at + k], cutoff2, invH2, norm);
  };
  std::size_t at = 0;
  for (; at + N <= n; at += N) lanes(r2 + at, out + at, at, N);
  if (at < n) {
    alignas(64) double q[HWY_MAX_BYTES / sizeof(double)] = {}, w[HWY_MAX_BYTES / sizeof(double)];
    for (std::size_t k = at; k < n; ++k) q[k - at] = r2[k];
    lanes(q, w, at, n - at);
    for (std::size_t k = at; k < n; ++k) out[k] = w[k - at];
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gsph {
HWY_EXPORT(GaussianKernelValueLanes);

void gaussianKernelValues(const double* r2, std::size_t n, double cutoff2, double invH2, double norm, double* out) {
  HWY_DYNAMIC_DISPATCH(GaussianKernelValueLanes)(r2, n, cutoff2, invH2, norm, out);
}

}  // namespace gsph
#endif
