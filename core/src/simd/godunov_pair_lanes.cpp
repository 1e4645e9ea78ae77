// The Godunov pair state in SIMD lanes (see simd/godunov_pair_lanes.hpp), compiled once per
// instruction set by Highway's foreach_target and chosen at run time (HWY_DYNAMIC_DISPATCH).
// Each line mirrors a line of the scalar code it replaces, in the same order of operations:
//   interfacePressure / riemannLogDensity / shockCurve / expm1Small  (riemann/riemann_solver.hpp, (4.4)-(4.5))
//   godunovPairV2 / V2Linear / cubicInterpolant / V2Cubic           (schemes/pair_forces.hpp, godunov_pair.hpp, §3)
//   GaussianKernel::gradFactor, portableExp                           (kernel/gaussian.hpp, portable_exp.hpp, §1)
// Lanes whose scalar code calls libm (expm1 beyond |d| = 1/16) or leaves the Newton budget
// of (4.4) are finished by that scalar code itself, lane by lane.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "simd/godunov_pair_lanes.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>

#include "gsph/kernel/portable_exp.hpp"
#include "gsph/riemann/riemann_solver.hpp"
#include "gsph/schemes/godunov_pair.hpp"
#include "gsph/simd/godunov_pair_lanes.hpp"
#include "simd/portable_exp_lanes-inl.h"

HWY_BEFORE_NAMESPACE();
namespace gsph {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using D64 = hn::ScalableTag<double>;
using V64 = hn::Vec<D64>;
constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

// Dot product in Eigen's order for fixed sizes 1-3: ((a0 b0 + a1 b1) + a2 b2).
HWY_INLINE V64 dotAt(D64 d, const double (*a)[kPairLanes], const V64* e, int dim, std::size_t at) {
  V64 s = hn::Mul(hn::Load(d, a[0] + at), e[0]);
  for (int k = 1; k < dim; ++k) s = hn::Add(s, hn::Mul(hn::Load(d, a[k] + at), e[k]));
  return s;
}

// g(z), g'(z) of the shock branch for z > 0 below 1/16 (shockCurve's Taylor series).
HWY_INLINE void shockCurveSmall(D64 d, V64 z, V64& g, V64& dg) {
  const V64 z2 = hn::Mul(z, z);
  g = hn::Mul(z, hn::Add(hn::Set(d, 1.0),
                         hn::Mul(z2, hn::Add(hn::Set(d, 1.0 / 24),
                                             hn::Mul(z2, hn::Add(hn::Set(d, 1.0 / 1920),
                                                                 hn::Mul(z2, hn::Set(d, 1.0 / 322560))))))));
  dg = hn::Add(hn::Set(d, 1.0),
               hn::Mul(z2, hn::Add(hn::Set(d, 1.0 / 8),
                                   hn::Mul(z2, hn::Add(hn::Set(d, 1.0 / 384), hn::Mul(z2, hn::Set(d, 1.0 / 46080)))))));
}

// expm1Small's Taylor branch (|d| < 1/16), Estrin's scheme as there.
HWY_INLINE V64 expm1Taylor(D64 d, V64 x) {
  const double c2 = 1.0 / 2, c3 = c2 / 3, c4 = c3 / 4, c5 = c4 / 5, c6 = c5 / 6, c7 = c6 / 7, c8 = c7 / 8, c9 = c8 / 9;
  const V64 x2 = hn::Mul(x, x), x4 = hn::Mul(x2, x2);
  const V64 q0 = hn::Add(hn::Add(hn::Set(d, 1.0), hn::Mul(x, hn::Set(d, c2))),
                         hn::Mul(x2, hn::Add(hn::Set(d, c3), hn::Mul(x, hn::Set(d, c4)))));
  const V64 q1 = hn::Add(hn::Add(hn::Set(d, c5), hn::Mul(x, hn::Set(d, c6))),
                         hn::Mul(x2, hn::Add(hn::Set(d, c7), hn::Mul(x, hn::Set(d, c8)))));
  return hn::Mul(x, hn::Add(q0, hn::Mul(x4, hn::Add(q1, hn::Mul(x4, hn::Set(d, c9))))));
}

// F(y) and F'(y) of (4.4) for one wave z = y - y_K, added to F, dF; lanes with a shock beyond
// z = 1/16 are flagged in `libm` and finished by the caller.
HWY_INLINE void addWave(D64 d, V64 z, V64& F, V64& dF, hn::Mask<D64>& libm) {
  const auto rare = hn::Le(z, hn::Zero(d));
  V64 g, dg;
  shockCurveSmall(d, z, g, dg);
  libm = hn::Or(libm, hn::AndNot(rare, hn::Ge(z, hn::Set(d, 0.0625))));
  F = hn::Add(F, hn::IfThenElse(rare, z, g));
  dF = hn::Add(dF, hn::IfThenElse(rare, hn::Set(d, 1.0), dg));
}

// V2Linear(Va, Vb, ds, h).
HWY_INLINE V64 v2Linear(D64 d, V64 Va, V64 Vb, V64 ds, V64 h) {
  const V64 C = hn::Div(hn::Sub(Va, Vb), ds), Dm = hn::Mul(hn::Set(d, 0.5), hn::Add(Va, Vb));
  return hn::Add(hn::Mul(hn::Mul(hn::Mul(hn::Mul(hn::Set(d, 0.25), C), C), h), h), hn::Mul(Dm, Dm));
}

// V2Cubic of cubicInterpolant(a, b, ds).
HWY_INLINE V64 v2Cubic(D64 d, V64 Va, V64 Vb, V64 dVa, V64 dVb, V64 ds, V64 h) {
  const V64 dV = hn::Sub(Va, Vb), sV = hn::Add(Va, Vb), ddV = hn::Sub(dVa, dVb), sdV = hn::Add(dVa, dVb);
  const V64 inv = hn::Div(hn::Set(d, 1.0), ds), inv2 = hn::Mul(inv, inv);
  const V64 A = hn::Mul(hn::Add(hn::Mul(hn::Mul(hn::Set(d, -2.0), dV), inv), sdV), inv2);
  const V64 B = hn::Mul(hn::Mul(hn::Set(d, 0.5), ddV), inv);
  const V64 C = hn::Sub(hn::Mul(hn::Mul(hn::Set(d, 1.5), dV), inv), hn::Mul(hn::Set(d, 0.25), sdV));
  const V64 Dc = hn::Sub(hn::Mul(hn::Set(d, 0.5), sV), hn::Mul(hn::Mul(hn::Set(d, 0.125), ddV), ds));
  const V64 h2 = hn::Mul(h, h), h4 = hn::Mul(h2, h2), h6 = hn::Mul(h4, h2);
  const V64 two = hn::Set(d, 2.0);
  const V64 t1 = hn::Mul(hn::Mul(hn::Mul(hn::Set(d, 15.0 / 64.0), h6), A), A);
  const V64 t2 = hn::Mul(hn::Mul(hn::Set(d, 3.0 / 16.0), h4), hn::Add(hn::Mul(hn::Mul(two, A), C), hn::Mul(B, B)));
  const V64 t3 = hn::Mul(hn::Mul(hn::Set(d, 0.25), h2), hn::Add(hn::Mul(hn::Mul(two, B), Dc), hn::Mul(C, C)));
  return hn::Add(hn::Add(hn::Add(t1, t2), t3), hn::Mul(Dc, Dc));
}

// V2Quintic of quinticInterpolant(a, b, ds).
HWY_INLINE V64 v2Quintic(D64 d, V64 Va, V64 Vb, V64 dVa, V64 dVb, V64 d2Va, V64 d2Vb, V64 ds, V64 h) {
  auto k = [&](double c) { return hn::Set(d, c); };
  const V64 dV = hn::Sub(Va, Vb), sV = hn::Add(Va, Vb), ddV = hn::Sub(dVa, dVb), sdV = hn::Add(dVa, dVb);
  const V64 dd2V = hn::Sub(d2Va, d2Vb), sd2V = hn::Add(d2Va, d2Vb);
  const V64 ds2 = hn::Mul(ds, ds), ds3 = hn::Mul(ds2, ds), ds4 = hn::Mul(ds3, ds), ds5 = hn::Mul(ds4, ds);
  const V64 A = hn::Add(hn::Sub(hn::Div(hn::Mul(k(6.0), dV), ds5), hn::Div(hn::Mul(k(3.0), sdV), ds4)),
                        hn::Div(hn::Mul(k(0.5), dd2V), ds3));
  const V64 B = hn::Add(hn::Div(hn::Mul(k(-0.5), ddV), ds3), hn::Div(hn::Mul(k(0.25), sd2V), ds2));
  const V64 C = hn::Sub(hn::Add(hn::Div(hn::Mul(k(-5.0), dV), ds3), hn::Div(hn::Mul(k(2.5), sdV), ds2)),
                        hn::Div(hn::Mul(k(0.25), dd2V), ds));
  const V64 Dq = hn::Sub(hn::Div(hn::Mul(k(0.75), ddV), ds), hn::Mul(k(0.125), sd2V));
  const V64 E = hn::Add(hn::Sub(hn::Div(hn::Mul(k(1.875), dV), ds), hn::Mul(k(0.4375), sdV)),
                        hn::Div(hn::Mul(dd2V, ds), k(32.0)));
  const V64 F = hn::Add(hn::Sub(hn::Mul(k(0.5), sV), hn::Div(hn::Mul(hn::Mul(k(5.0), ddV), ds), k(32.0))),
                        hn::Div(hn::Mul(sd2V, ds2), k(64.0)));
  const V64 h2 = hn::Mul(h, h), h4 = hn::Mul(h2, h2), h6 = hn::Mul(h4, h2), h8 = hn::Mul(h4, h4), h10 = hn::Mul(h8, h2);
  const V64 two = k(2.0);
  const V64 t1 = hn::Mul(hn::Mul(hn::Mul(k(945.0 / 1024.0), h10), A), A);
  const V64 t2 = hn::Mul(hn::Mul(k(105.0 / 256.0), h8), hn::Add(hn::Mul(hn::Mul(two, A), C), hn::Mul(B, B)));
  const V64 t3 = hn::Mul(hn::Mul(k(15.0 / 64.0), h6),
                         hn::Add(hn::Add(hn::Mul(hn::Mul(two, A), E), hn::Mul(hn::Mul(two, B), Dq)), hn::Mul(C, C)));
  const V64 t4 = hn::Mul(hn::Mul(k(3.0 / 16.0), h4),
                         hn::Add(hn::Add(hn::Mul(hn::Mul(two, B), F), hn::Mul(hn::Mul(two, C), E)), hn::Mul(Dq, Dq)));
  const V64 t5 = hn::Mul(hn::Mul(k(0.25), h2), hn::Add(hn::Mul(hn::Mul(two, Dq), F), hn::Mul(E, E)));
  return hn::Add(hn::Add(hn::Add(hn::Add(hn::Add(t1, t2), t3), t4), t5), hn::Mul(F, F));
}

HWY_INLINE bool anyLane(D64 d, hn::Mask<D64> m) { return !hn::AllFalse(d, m); }

// addLimitedSlopes (schemes/second_order_states.hpp) where `apply`: both slopes scaled by
// f = dQ / reach where |reach| > |dQ|, nothing where they differ in sign or from dQ.
HWY_INLINE void addLimitedSlopes(D64 d, hn::Mask<D64> apply, V64 si, V64 sj, V64 dQ, V64 ds, V64 right, V64 left,
                                 V64& R, V64& L) {
  const V64 zero = hn::Zero(d);
  const auto skip = hn::Or(hn::Le(hn::Mul(si, sj), zero), hn::Le(hn::Mul(si, dQ), zero));
  const auto use = hn::AndNot(skip, apply);
  const V64 reach = hn::Mul(hn::Mul(hn::Set(d, 0.5), hn::Add(si, sj)), ds);
  const V64 f = hn::IfThenElse(hn::Gt(hn::Abs(reach), hn::Abs(dQ)), hn::Div(dQ, reach), hn::Set(d, 1.0));
  R = hn::IfThenElse(use, hn::Add(R, hn::Mul(hn::Mul(f, si), right)), R);
  L = hn::IfThenElse(use, hn::Add(L, hn::Mul(hn::Mul(f, sj), left)), L);
}

// reconstructedRiemannStates (schemes/pair_forces.hpp) from the gathered slopes, a = i (right),
// b = j (left): s* of linearInterfacePosition, u = v . e, secondOrderStates; stored in L.yL ... L.uR.
HWY_INLINE void reconstructStates(D64 d, GodunovPairLanes& L, std::size_t at, const V64* e, int dim, V64 ds, V64 h,
                                  V64 Cs, double halfCsDt) {
  const V64 Va = hn::Load(d, L.Va + at), Vb = hn::Load(d, L.Vb + at);
  const V64 C = hn::Div(hn::Sub(Va, Vb), ds), Dm = hn::Mul(hn::Set(d, 0.5), hn::Add(Va, Vb));
  const V64 s2 = hn::Mul(hn::Mul(hn::Set(d, 0.25), h), h);
  const V64 sStar = hn::Div(hn::Mul(hn::Mul(hn::Mul(hn::Set(d, 2.0), C), Dm), s2),
                            hn::Add(hn::Mul(hn::Mul(C, C), s2), hn::Mul(Dm, Dm)));
  const V64 uA = dotAt(d, L.va, e, dim, at), uB = dotAt(d, L.vb, e, dim, at);
  const V64 yA = hn::Load(d, L.logRhoA + at), yB = hn::Load(d, L.logRhoB + at);
  V64 yR = yA, uR = uA, yL = yB, uL = uB;
  const auto smooth = hn::Not(hn::Ge(hn::Mul(hn::Set(d, 3.0), hn::Sub(uB, uA)), Cs));  // else first order
  if (anyLane(d, smooth)) {
    const V64 halfDs = hn::Mul(hn::Set(d, 0.5), ds), shift = hn::Set(d, halfCsDt);
    const V64 right = hn::Add(hn::Sub(sStar, halfDs), shift), left = hn::Sub(hn::Add(sStar, halfDs), shift);
    addLimitedSlopes(d, smooth, hn::Load(d, L.dyA + at), hn::Load(d, L.dyB + at), hn::Sub(yA, yB), ds, right, left,
                     yR, yL);
    addLimitedSlopes(d, smooth, hn::Load(d, L.duA + at), hn::Load(d, L.duB + at), hn::Sub(uA, uB), ds, right, left,
                     uR, uL);
  }
  hn::Store(yL, d, L.yL + at), hn::Store(uL, d, L.uL + at), hn::Store(yR, d, L.yR + at), hn::Store(uR, d, L.uR + at);
}

// Lanes with a negative Bernstein coefficient of the cubic / quintic spline (splineBernstein, the
// same operations): the candidates on which splineVolumeGoesNegative decides, lane by lane.
HWY_INLINE hn::Mask<D64> anyNegative(D64 d, std::initializer_list<V64> b) {
  auto m = hn::FirstN(d, 0);
  for (const V64& v : b) m = hn::Or(m, hn::Lt(v, hn::Zero(d)));
  return m;
}
HWY_INLINE hn::Mask<D64> cubicBernsteinNegative(D64 d, V64 Va, V64 Vb, V64 dVa, V64 dVb, V64 ds) {
  const V64 three = hn::Set(d, 3.0);
  return anyNegative(d, {Vb, hn::Add(Vb, hn::Div(hn::Mul(ds, dVb), three)),
                         hn::Sub(Va, hn::Div(hn::Mul(ds, dVa), three)), Va});
}
HWY_INLINE hn::Mask<D64> quinticBernsteinNegative(D64 d, V64 Va, V64 Vb, V64 dVa, V64 dVb, V64 d2Va, V64 d2Vb,
                                                  V64 ds) {
  const V64 two = hn::Set(d, 2.0), five = hn::Set(d, 5.0), twenty = hn::Set(d, 20.0), ds2 = hn::Mul(ds, ds);
  const V64 b1 = hn::Add(Vb, hn::Div(hn::Mul(ds, dVb), five));
  const V64 b2 = hn::Add(hn::Add(Vb, hn::Div(hn::Mul(hn::Mul(two, ds), dVb), five)), hn::Div(hn::Mul(ds2, d2Vb), twenty));
  const V64 b3 = hn::Add(hn::Sub(Va, hn::Div(hn::Mul(hn::Mul(two, ds), dVa), five)), hn::Div(hn::Mul(ds2, d2Va), twenty));
  const V64 b4 = hn::Sub(Va, hn::Div(hn::Mul(ds, dVa), five));
  return anyNegative(d, {Vb, b1, b2, b3, b4, Va});
}

// Lane k of a mask, through a stored vector (portable across targets).
HWY_INLINE void maskLanes(D64 d, hn::Mask<D64> m, double* out) { hn::Store(hn::VecFromMask(d, m), d, out); }

void ComputeGodunovPairLanes(GodunovPairLanes& L, std::size_t n, const GodunovPairConstants& c) {
  const D64 d;
  const std::size_t N = hn::Lanes(d);
  const int dim = c.dimension;
  const V64 h = hn::Set(d, c.h), invCs = hn::Set(d, 1.0 / c.Cs), Cs2 = hn::Set(d, c.Cs * c.Cs);
  const V64 rho0 = hn::Set(d, c.rho0), zero = hn::Zero(d);
  alignas(64) double flag[kMaxLanes], yLane[kMaxLanes];
  for (std::size_t at = 0; at < n; at += N) {
    const V64 r2 = hn::Load(d, L.r2 + at);
    const V64 ds = hn::Sqrt(r2);
    const V64 invDs = hn::Div(hn::Set(d, 1.0), ds);
    V64 e[3];
    for (int k = 0; k < dim; ++k) e[k] = hn::Mul(hn::Load(d, L.x[k] + at), invDs);
    const V64 rhoA = hn::Load(d, L.rhoA + at), logA = hn::Load(d, L.logRhoA + at);
    V64 Pstar;
    if (c.riemann) {
      // Left state b, right state a: riemannLogDensity(y_b, v_b.e, y_a, v_a.e, Cs), or of the
      // second-order states (reconstructedInterfacePressure).
      const bool so = c.secondOrder;
      if (so) reconstructStates(d, L, at, e, dim, ds, h, hn::Set(d, c.Cs), 0.5 * c.Cs * c.reconstructionDt);
      const V64 yL = so ? hn::Load(d, L.yL + at) : hn::Load(d, L.logRhoB + at), yR = so ? hn::Load(d, L.yR + at) : logA;
      const V64 du = so ? hn::Mul(hn::Sub(hn::Load(d, L.uL + at), hn::Load(d, L.uR + at)), invCs)
                        : hn::Mul(hn::Sub(dotAt(d, L.vb, e, dim, at), dotAt(d, L.va, e, dim, at)), invCs);
      V64 y = hn::Mul(hn::Set(d, 0.5), hn::Add(hn::Add(yL, yR), du));
      auto active = hn::Gt(y, hn::Min(yL, yR));
      auto libm = hn::FirstN(d, 0);
      for (int it = 0; it < kRiemannNewtonLimit && anyLane(d, active); ++it) {
        V64 F = hn::Neg(du), dF = zero;
        auto needsLibm = hn::FirstN(d, 0);
        addWave(d, hn::Sub(y, yL), F, dF, needsLibm);
        addWave(d, hn::Sub(y, yR), F, dF, needsLibm);
        needsLibm = hn::And(needsLibm, active);
        libm = hn::Or(libm, needsLibm);
        active = hn::AndNot(needsLibm, active);  // finished by the scalar solver below
        const V64 step = hn::Div(F, dF);
        y = hn::IfThenElse(active, hn::Sub(y, step), y);
        active = hn::AndNot(hn::Lt(hn::Abs(step), hn::Set(d, 1e-9)), active);
      }
      libm = hn::Or(libm, active);  // out of Newton steps: the scalar solver's robust path
      hn::Store(y, d, yLane);
      if (anyLane(d, libm)) {
        maskLanes(d, libm, flag);
        for (std::size_t k = 0; k < N; ++k)
          if (flag[k] != 0.0) {
            const std::size_t q = at + k;
            if (so) {
              yLane[k] = riemannLogDensity(L.yL[q], L.uL[q], L.yR[q], L.uR[q], c.Cs);
              continue;
            }
            const double inv = 1.0 / std::sqrt(L.r2[q]);
            double ua = L.va[0][q] * (L.x[0][q] * inv), ub = L.vb[0][q] * (L.x[0][q] * inv);
            for (int m = 1; m < dim; ++m) {
              ua += L.va[m][q] * (L.x[m][q] * inv);
              ub += L.vb[m][q] * (L.x[m][q] * inv);
            }
            yLane[k] = riemannLogDensity(L.logRhoB[q], ub, L.logRhoA[q], ua, c.Cs);
          }
        y = hn::Load(d, yLane);
      }
      // P* = P(rho_a) + Cs^2 rho_a expm1(y* - y_a)  (4.5).
      const V64 dy = hn::Sub(y, logA);
      V64 em1 = expm1Taylor(d, dy);
      const auto wide = hn::Ge(hn::Abs(dy), hn::Set(d, 0.0625));
      if (anyLane(d, wide)) {
        alignas(64) double dyLane[kMaxLanes], emLane[kMaxLanes];
        maskLanes(d, wide, flag);
        hn::Store(dy, d, dyLane);
        hn::Store(em1, d, emLane);
        for (std::size_t k = 0; k < N; ++k)
          if (flag[k] != 0.0) emLane[k] = std::expm1(dyLane[k]);
        em1 = hn::Load(d, emLane);
      }
      Pstar = hn::Add(hn::Mul(Cs2, hn::Sub(rhoA, rho0)), hn::Mul(hn::Mul(Cs2, rhoA), em1));
    } else {
      Pstar = hn::Mul(hn::Set(d, 0.5), hn::Add(hn::Load(d, L.Pa + at), hn::Load(d, L.Pb + at)));
    }
    hn::Store(Pstar, d, L.Pstar + at);
    // V2_ij with the interpolation of the sign of P* and the safeguard (§3).
    const V64 Va = hn::Load(d, L.Va + at), Vb = hn::Load(d, L.Vb + at);
    const V64 linear = v2Linear(d, Va, Vb, ds, h);
    V64 V2 = linear;
    const auto positive = hn::Gt(Pstar, zero), none = hn::FirstN(d, 0);
    const auto cubic = hn::Or(c.positive == Interpolation::Cubic ? positive : none,
                              c.nonPositive == Interpolation::Cubic ? hn::Not(positive) : none);
    const auto quintic = hn::Or(c.positive == Interpolation::Quintic ? positive : none,
                                c.nonPositive == Interpolation::Quintic ? hn::Not(positive) : none);
    if (anyLane(d, hn::Or(cubic, quintic))) {
      const V64 dVa = dotAt(d, L.gradVa, e, dim, at), dVb = dotAt(d, L.gradVb, e, dim, at);
      V64 spline = linear;
      auto candidates = hn::FirstN(d, 0);  // positivity of V on the pair (§3)
      if (anyLane(d, cubic)) {
        spline = hn::IfThenElse(cubic, v2Cubic(d, Va, Vb, dVa, dVb, ds, h), spline);
        candidates = hn::And(cubic, cubicBernsteinNegative(d, Va, Vb, dVa, dVb, ds));
      }
      if (anyLane(d, quintic)) {
        const V64 d2Va = hn::Load(d, L.d2Va + at), d2Vb = hn::Load(d, L.d2Vb + at);
        spline = hn::IfThenElse(quintic, v2Quintic(d, Va, Vb, dVa, dVb, d2Va, d2Vb, ds, h), spline);
        candidates = hn::Or(candidates, hn::And(quintic, quinticBernsteinNegative(d, Va, Vb, dVa, dVb, d2Va, d2Vb, ds)));
      }
      auto use = hn::Or(cubic, quintic);
      if (anyLane(d, candidates)) {  // decided by the scalar test; linear where V goes negative
        alignas(64) double quinticLane[kMaxLanes], dsLane[kMaxLanes], dVaLane[kMaxLanes], dVbLane[kMaxLanes];
        alignas(64) double negative[kMaxLanes];
        maskLanes(d, candidates, flag);
        maskLanes(d, quintic, quinticLane);
        hn::Store(ds, d, dsLane);
        hn::Store(dVa, d, dVaLane);
        hn::Store(dVb, d, dVbLane);
        for (std::size_t k = 0; k < N; ++k) {
          negative[k] = 0.0;
          if (flag[k] == 0.0) continue;
          const std::size_t q = at + k;
          const bool quinticHere = quinticLane[k] != 0.0;
          const AxisState a{L.Va[q], dVaLane[k], quinticHere ? L.d2Va[q] : 0.0};
          const AxisState b{L.Vb[q], dVbLane[k], quinticHere ? L.d2Vb[q] : 0.0};
          if (splineVolumeGoesNegative(quinticHere ? Interpolation::Quintic : Interpolation::Cubic, a, b, dsLane[k]))
            negative[k] = 1.0;
        }
        use = hn::AndNot(hn::Ne(hn::Load(d, negative), zero), use);
      }
      if (c.safeguard) {
        const V64 rhoBar = hn::Mul(hn::Set(d, 0.5), hn::Add(rhoA, hn::Load(d, L.rhoB + at)));
        use = hn::AndNot(hn::Gt(hn::Mul(spline, hn::Mul(rhoBar, rhoBar)), hn::Set(d, 10.0)), use);
      }
      V2 = hn::IfThenElse(use, spline, linear);
    }
    hn::Store(V2, d, L.V2 + at);
    // F = -2/(2h^2) W(r2, sqrt2 h), W = norm exp(-r2/(2h^2)) within the cut-off (§1), with the
    // kernel's exp (portableExp) in lanes; arguments outside its range go to the scalar kernel.
    {
      const V64 q2 = hn::Load(d, L.r2 + at);
      const V64 arg = hn::Mul(hn::Neg(q2), hn::Set(d, c.invH2Sqrt2));
      const auto inside = hn::Not(hn::Gt(q2, hn::Set(d, c.cutoff2Sqrt2)));
      const V64 w = hn::IfThenElseZero(inside, hn::Mul(hn::Set(d, c.normSqrt2), portableExpLanes(d, arg)));
      hn::Store(hn::Mul(hn::Set(d, -2.0 * c.invH2Sqrt2), w), d, L.F + at);
      const auto outOfRange = hn::And(inside, hn::Lt(arg, hn::Set(d, PortableExpConstants::kMin)));
      if (anyLane(d, outOfRange))
        for (std::size_t k = 0; k < N; ++k) {
          const double r2k = L.r2[at + k];
          const double wk = r2k > c.cutoff2Sqrt2 ? 0.0 : c.normSqrt2 * portableExp(-r2k * c.invH2Sqrt2);
          L.F[at + k] = -2.0 * c.invH2Sqrt2 * wk;
        }
    }
  }
}

int64_t CurrentSimdTarget() { return HWY_TARGET; }

}  // namespace HWY_NAMESPACE
}  // namespace gsph
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace gsph {
HWY_EXPORT(ComputeGodunovPairLanes);
HWY_EXPORT(CurrentSimdTarget);

bool godunovPairLanesCover(const SchemeOptions& o) { return o.method == Method::GodunovSPH; }

void computeGodunovPairLanes(GodunovPairLanes& lanes, std::size_t n, const GodunovPairConstants& c) {
  // Padding: lanes [n, kPairLanes) repeat lane 0, so every vector sees finite, valid states.
  if (n == 0) return;
  const std::size_t padded = std::min(kPairLanes, (n + 7) / 8 * 8);
  for (std::size_t q = n; q < padded; ++q) {
    for (int k = 0; k < 3; ++k) {
      lanes.x[k][q] = lanes.x[k][0];
      lanes.va[k][q] = lanes.va[k][0];
      lanes.vb[k][q] = lanes.vb[k][0];
      lanes.gradVa[k][q] = lanes.gradVa[k][0];
      lanes.gradVb[k][q] = lanes.gradVb[k][0];
    }
    lanes.r2[q] = lanes.r2[0];
    lanes.rhoA[q] = lanes.rhoA[0], lanes.rhoB[q] = lanes.rhoB[0], lanes.Pa[q] = lanes.Pa[0], lanes.Pb[q] = lanes.Pb[0];
    lanes.logRhoA[q] = lanes.logRhoA[0], lanes.logRhoB[q] = lanes.logRhoB[0];
    lanes.Va[q] = lanes.Va[0], lanes.Vb[q] = lanes.Vb[0];
    lanes.d2Va[q] = lanes.d2Va[0], lanes.d2Vb[q] = lanes.d2Vb[0];
    lanes.dyA[q] = lanes.dyA[0], lanes.dyB[q] = lanes.dyB[0], lanes.duA[q] = lanes.duA[0], lanes.duB[q] = lanes.duB[0];
  }
  HWY_DYNAMIC_DISPATCH(ComputeGodunovPairLanes)(lanes, padded, c);
}

std::string simdTargetName() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(CurrentSimdTarget)()); }

void restrictSimdToBaseline(bool baselineOnly) { restrictSimdTo(baselineOnly ? HWY_STATIC_TARGET : 0); }

std::vector<std::int64_t> supportedSimdTargets() {
  std::vector<std::int64_t> out;
  const std::int64_t supported = hwy::SupportedTargets() & HWY_TARGETS;
  for (std::int64_t bit = 1; bit != 0 && bit <= HWY_TARGETS; bit <<= 1)
    if (supported & bit) out.push_back(bit);
  return out;
}

void restrictSimdTo(std::int64_t target) { hwy::SetSupportedTargetsForTest(target); }

std::string simdTargetName(std::int64_t target) { return hwy::TargetName(target); }

}  // namespace gsph
#endif
