// exp(x) of the kernel (kernel/gaussian.hpp, docs/equations.md §1) from IEEE add, sub and mul
// only, so that it gives the same bits on every CPU and in SIMD lanes (the lane version in
// simd/godunov_pair_lanes.cpp performs these operations in this order). glibc's exp chooses an
// FMA or a non-FMA variant by CPU, and a libm call per lane kept the pair state scalar.
//   x = n ln2 + r with n = nearest integer to x / ln2 (Cody and Waite: ln2 = ln2Hi + ln2Lo,
//   n ln2Hi exact for |n| < 2^20), |r| <= ln2 / 2; exp(r) by its Taylor polynomial of degree 13
//   (truncation below 6e-18 relative) as 1 + (r + r^2 E(r)), E in Estrin's form (four levels of
//   products instead of Horner's thirteen: the latency of one call); exp(x) = 2^n exp(r).
// Error: the reduction's and the last two additions' roundings, each at most half a unit of a
// value below 1.5, keep it under 2 units in the last place (asserted against expl in long double,
// tests/core/kernel/portable_exp_test.cpp; largest seen over 4e6 arguments 0.997, and 10 % of the
// results are not correctly rounded). Outside [-708, 709], and for NaN, std::exp.
#pragma once
#include <bit>
#include <cmath>
#include <cstdint>

namespace gsph {

struct PortableExpConstants {
  static constexpr double kLog2e = 1.4426950408889634;
  static constexpr double kShifter = 0x1.8p52;  // x + kShifter - kShifter rounds x to an integer
  static constexpr double kLn2Hi = 0x1.62e42fee00000p-1;
  static constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
  static constexpr double kMin = -708.0, kMax = 709.0;
  // 1/k!, k = 0 ... 13.
  static constexpr double kTaylor[14] = {1.0,          1.0,           0.5,            1.0 / 6.0,       1.0 / 24.0,
                                         1.0 / 120.0,  1.0 / 720.0,   1.0 / 5040.0,   1.0 / 40320.0,   1.0 / 362880.0,
                                         1.0 / 3628800.0, 1.0 / 39916800.0, 1.0 / 479001600.0, 1.0 / 6227020800.0};
};

inline double portableExp(double x) {
  using C = PortableExpConstants;
  if (!(x >= C::kMin && x <= C::kMax)) return std::exp(x);
  const double t = x * C::kLog2e + C::kShifter;
  const double n = t - C::kShifter;
  const double r = (x - n * C::kLn2Hi) - n * C::kLn2Lo;
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double* c = C::kTaylor;
  // exp(r) = 1 + (r + r^2 E(r)), E = sum_{k>=2} r^(k-2) / k! by Estrin; 1 added last.
  const double e0 = c[2] + c[3] * r, e1 = c[4] + c[5] * r, e2 = c[6] + c[7] * r;
  const double e3 = c[8] + c[9] * r, e4 = c[10] + c[11] * r, e5 = c[12] + c[13] * r;
  const double E = ((e0 + e1 * r2) + (e2 + e3 * r2) * r4) + (e4 + e5 * r2) * r8;
  const double p = 1.0 + (r + r2 * E);
  const std::int64_t ni = std::bit_cast<std::int64_t>(t) - std::bit_cast<std::int64_t>(C::kShifter);
  return p * std::bit_cast<double>((ni + 1023) << 52);
}

}  // namespace gsph
