// Pure pair functions of the equations of motion. Each returns the acceleration of particle i
// due to j per unit mass m_j, from the two particles' states and x_ij = x_i - x_j only.
//   Godunov SPH (docs/equations.md §3; seed eq. 2):   -2 P*_ij V2_ij(h) grad_i W(x_ij, sqrt(2) h)
//   Standard SPH (§7):  -(P_i/rho_i^2 + P_j/rho_j^2 + AS_ij + Pi_ij) grad_i W(x_ij, h)
// Antisymmetry: f(i, j, x_ij) = -f(j, i, x_ji) (checked in the tests).
#pragma once
#include <cmath>

#include "gsph/elastic/stress.hpp"
#include "gsph/eos/linear_eos.hpp"
#include "gsph/kernel/gaussian.hpp"
#include "gsph/riemann/riemann_solver.hpp"
#include "gsph/schemes/godunov_pair.hpp"
#include "gsph/schemes/scheme_options.hpp"
#include "gsph/schemes/second_order_states.hpp"

namespace gsph {

template <int D>
struct PairParticle {
  // What every pair state reads first, together (80 bytes in 3-D), then the Hessian (quintic).
  Vec<D> v;
  double rho, P;
  Vec<D> gradV;  // grad(1/rho)
  double logRho; // ln rho, for the Riemann solver
  double V;      // 1 / rho
  Mat<D> hessV;  // grad grad(1/rho)
  // (grad v)^ab = d v^a / d x^b where second-order states (4.10) need it, else null: a pointer
  // into the evaluator's array, so the states the pair loops read stay small.
  const Mat<D>* gradVel = nullptr;
  // grad ln rho for second-order states where rho is not the kernel sum (solids: the corrected
  // gradient of the continuity density, §5), else null: the slope is then -rho grad V.
  const Vec<D>* gradLogRho = nullptr;
};

// The only way pair states are made, so that logRho and V always match rho.
template <int D>
PairParticle<D> makePairParticle(const Vec<D>& v, double rho, double P, const Vec<D>& gradV, const Mat<D>& hessV,
                                 const Mat<D>* gradVel = nullptr, const Vec<D>* gradLogRho = nullptr) {
  return {v, rho, P, gradV, std::log(rho), 1.0 / rho, hessV, gradVel, gradLogRho};
}

// P*_ij with left state j and right state i along e_ij (docs/equations.md §4). The Riemann P* is
// Cs^2 (rho* - rho0) written as P(rho_i) + Cs^2 rho_i (e^(y* - y_i) - 1): rho* - rho0 without
// the cancellation of two nearly equal densities.
template <int D>
double interfacePressure(InterfacePressure kind, const PairParticle<D>& i, const PairParticle<D>& j,
                         const Vec<D>& e, const LinearEos& eos) {
  if (kind == InterfacePressure::Mean) return 0.5 * (i.P + j.P);
  const double y = riemannLogDensity(j.logRho, j.v.dot(e), i.logRho, i.v.dot(e), eos.Cs);
  return eos.pressure(i.rho) + eos.Cs * eos.Cs * i.rho * expm1Small(y - i.logRho);
}

// The slopes of (4.10) along the pair axis e: e . grad ln rho (-rho e . grad V for the summation
// density) and e . (grad v) e (zero where the velocity gradient is not kept).
template <int D>
double logDensitySlope(const PairParticle<D>& q, const Vec<D>& e) {
  return q.gradLogRho ? e.dot(*q.gradLogRho) : -q.rho * e.dot(q.gradV);
}
template <int D>
double velocitySlope(const PairParticle<D>& q, const Vec<D>& e) {
  return q.gradVel ? e.dot(*q.gradVel * e) : 0.0;
}

// Second-order states (4.10): ln rho and u = v . e reconstructed to the interface s* of the
// linear interpolant with the slopes above, time-centred for second_centred only. Left = j,
// right = i.
template <int D>
RiemannStates reconstructedRiemannStates(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& e,
                                         double ds, double h, const SchemeOptions& o, double Cs) {
  const double sStar = linearInterfacePosition(i.V, j.V, ds, h);
  const AxisFlowState si{i.logRho, i.v.dot(e), logDensitySlope(i, e), velocitySlope(i, e)};
  const AxisFlowState sj{j.logRho, j.v.dot(e), logDensitySlope(j, e), velocitySlope(j, e)};
  const double dt = o.reconstruction == Reconstruction::SecondCentred ? o.reconstructionDt : 0.0;
  return secondOrderStates(si, sj, ds, sStar, Cs, dt);
}

// The Riemann P* from the second-order states; P* relative to P_i as in (4.5).
template <int D>
double reconstructedInterfacePressure(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& e, double ds,
                                      double h, const SchemeOptions& o, const LinearEos& eos) {
  const RiemannStates st = reconstructedRiemannStates<D>(i, j, e, ds, h, o, eos.Cs);
  const double y = riemannLogDensity(st.yL, st.uL, st.yR, st.uR, eos.Cs);
  return eos.pressure(i.rho) + eos.Cs * eos.Cs * i.rho * expm1Small(y - i.logRho);
}

// Interpolation for a pair from the sign of the pair pressure (§3; one for both signs unless auto).
inline Interpolation resolveInterpolation(const SchemeOptions& o, double pairPressure) {
  return pairPressure > 0.0 ? o.interpolation.positive : o.interpolation.nonPositive;
}

struct GodunovPairDetail {
  double Pstar, V2;
  Interpolation used;
  bool negativeVolume = false;  // the spline V(s) went negative on the pair: linear was used
};

// V2_ij(h) of the pair with the interpolation resolved from the sign of the pair pressure
// (docs/equations.md §3, incl. the positivity fallback and the safeguard); shared by the fluid
// and solid Godunov pair terms.
template <int D>
double godunovPairV2(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& e, double ds, double h,
                     const SchemeOptions& o, double pairPressure, Interpolation* used = nullptr,
                     bool* negativeVolume = nullptr) {
  Interpolation interp = resolveInterpolation(o, pairPressure);
  const double Vi = i.V, Vj = j.V;
  double V2;
  if (interp == Interpolation::Linear) {
    V2 = V2Linear(Vi, Vj, ds, h);
  } else {
    AxisState si{Vi, e.dot(i.gradV), 0.0}, sj{Vj, e.dot(j.gradV), 0.0};
    if (interp == Interpolation::Quintic) {
      si.d2V = e.dot(i.hessV * e);
      sj.d2V = e.dot(j.hessV * e);
    }
    if (splineVolumeGoesNegative(interp, si, sj, ds)) {  // positivity of V on the pair (§3)
      V2 = V2Linear(Vi, Vj, ds, h);
      interp = Interpolation::Linear;
      if (negativeVolume) *negativeVolume = true;
    } else {
      V2 = V2ij(interp, si, sj, ds, h);
    }
    if (o.interpolation.safeguard && interp != Interpolation::Linear) {
      const double rhoBar = 0.5 * (i.rho + j.rho);
      if (V2 * (rhoBar * rhoBar) > 10.0) {  // safeguard of §3: V2 > 10 / rho_bar^2
        V2 = V2Linear(Vi, Vj, ds, h);
        interp = Interpolation::Linear;
      }
    }
  }
  if (used) *used = interp;
  return V2;
}

// P*_ij, V2_ij and the interpolation used, shared by the fluid and solid Godunov pair terms.
// The sign that selects the interpolation is that of the pressure the pair exerts, P*
// (equal to P_i + P_j's sign for P* = mean, the case of the stability analysis).
template <int D>
GodunovPairDetail godunovPairState(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& xij, double r2,
                                   double h, const SchemeOptions& o, const LinearEos& eos) {
  const double ds = std::sqrt(r2);
  const Vec<D> e = xij * (1.0 / ds);
  const double Pstar = o.reconstruction != Reconstruction::First && o.interfacePressure == InterfacePressure::Riemann
                           ? reconstructedInterfacePressure<D>(i, j, e, ds, h, o, eos)
                           : interfacePressure<D>(o.interfacePressure, i, j, e, eos);
  GodunovPairDetail g{Pstar, 0.0, Interpolation::Linear, false};
  g.V2 = godunovPairV2<D>(i, j, e, ds, h, o, Pstar, &g.used, &g.negativeVolume);
  return g;
}

// Godunov SPH pair term as a scalar c with a_i = c x_ij per unit m_j (§3, seed eq. 2):
// c = -2 P*_ij V2_ij(h) F_ij, grad_i W(x_ij, sqrt(2) h) = F_ij x_ij. kernel2 is W(., sqrt(2) h);
// h the smoothing length of V2_ij(h).
template <int D>
double godunovPairScalar(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& xij, double r2,
                         const GaussianKernel<D>& kernel2, double h, const SchemeOptions& o, const LinearEos& eos) {
  const GodunovPairDetail g = godunovPairState<D>(i, j, xij, r2, h, o, eos);
  return -2.0 * g.Pstar * g.V2 * kernel2.gradFactor(r2);
}

template <int D>
Vec<D> godunovPairAcceleration(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& xij,
                               const GaussianKernel<D>& kernel2, double h, const SchemeOptions& o,
                               const LinearEos& eos) {
  return godunovPairScalar<D>(i, j, xij, xij.squaredNorm(), kernel2, h, o, eos) * xij;
}

// Monaghan artificial viscosity Pi_ij (Monaghan 1992), zero for receding pairs.
template <int D>
double artificialViscosity(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& xij, double h,
                           double Cs, double alpha, double beta) {
  const double vr = (i.v - j.v).dot(xij);
  if (vr >= 0.0) return 0.0;
  const double mu = h * vr / (xij.squaredNorm() + 0.01 * h * h);
  return (-alpha * Cs * mu + beta * mu * mu) / (0.5 * (i.rho + j.rho));
}

// Fluid artificial stress R = eps |P|/rho^2 for P < 0, else 0 (Monaghan 2000; §7).
inline double artificialStressR(double P, double rho, double eps) { return P < 0.0 ? eps * (-P) / (rho * rho) : 0.0; }

// Standard SPH pair term (§7) as a scalar c with a_i = c x_ij per unit m_j.
template <int D>
double standardPairScalar(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& xij, double r2,
                          const GaussianKernel<D>& kernel, const SchemeOptions& o, const LinearEos& eos) {
  double factor = i.P / (i.rho * i.rho) + j.P / (j.rho * j.rho);
  if (o.method == Method::ArtificialStressSPH) {
    const double Ri = artificialStressR(i.P, i.rho, o.artificialStressEpsilon);
    const double Rj = artificialStressR(j.P, j.rho, o.artificialStressEpsilon);
    const double f = kernel.W(r2) / kernel.W(o.initialSpacing * o.initialSpacing);
    factor += std::pow(f, o.artificialStressExponent) * (Ri + Rj);
  }
  if (o.artificialViscosity)
    factor += artificialViscosity<D>(i, j, xij, kernel.h(), eos.Cs, o.viscosityAlpha, o.viscosityBeta);
  return -factor * kernel.gradFactor(r2);
}

template <int D>
Vec<D> standardPairAcceleration(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& xij,
                                const GaussianKernel<D>& kernel, const SchemeOptions& o, const LinearEos& eos) {
  return standardPairScalar<D>(i, j, xij, xij.squaredNorm(), kernel, o, eos) * xij;
}

// ---- Elastic solids (docs/equations.md §5, §7; seed eq. 12; SI17; GMS01) ----
// Each solid pair function returns the acceleration of i per unit m_j and the pair weight g_ij
// of the velocity gradient, L_i = c_i sum_j m_j (v_j - v_i) g_ij^T (c_i = rho_i for Godunov SPH,
// 1 / rho_i for standard SPH). Both are antisymmetric under (i, j, x_ij) -> (j, i, -x_ij).
template <int D>
struct SolidPairTerm {
  Vec<D> acceleration;    // = stressFactor * gradientWeight
  Vec<D> gradientWeight;  // g_ij, antisymmetric in (i, j)
  Mat<D> stressFactor;    // M_ij, symmetric in (i, j): 2 sigma* (Godunov) or the GMS01 bracket
};

// Godunov SPH for solids (seed eq. 12): a_i^a = 2 sum_j m_j sigma*^{ab}_ij V2_ij(h) d_b W(x_ij, sqrt2 h),
// sigma* = -P*_ij I + S*_ij, S* = (S_i + S_j) / 2 (seed), P* as for fluids (§4). The
// interpolation follows the sign of P* (§5, as §3). Velocity gradient consistent with the
// equation of motion (§5): with v* = (v_i + v_j)/2, (grad v)_i / rho_i = sum_j m_j (v* - v_i) (x) G_ij,
// G_ij = 2 V2_ij grad_i W(x_ij, sqrt2 h), i.e. g_ij = V2_ij grad_i W(x_ij, sqrt2 h).
// The two pair scalars of the Godunov solid term: P*_ij and V2_ij(h) F_ij with
// grad_i W(x_ij, sqrt2 h) = F_ij x_ij, so that g_ij = gradientFactor x_ij. Evaluated once per
// pair, lower index first (ForceEvaluator), and shared by both particles and both passes' terms.
struct GodunovSolidScalars {
  double Pstar;
  double gradientFactor;
};

template <int D>
GodunovSolidScalars godunovSolidScalars(const PairParticle<D>& i, const PairParticle<D>& j, const Vec<D>& xij,
                                        const GaussianKernel<D>& kernel2, double h, const SchemeOptions& o,
                                        const LinearEos& eos) {
  const double r2 = xij.squaredNorm();
  const GodunovPairDetail pair = godunovPairState<D>(i, j, xij, r2, h, o, eos);
  return {pair.Pstar, pair.V2 * kernel2.gradFactor(r2)};
}

// The solid pair term from its scalars: sigma* = -P* I + (S_i + S_j)/2, a = 2 sigma* g (seed eq. 12).
template <int D>
SolidPairTerm<D> godunovSolidPairTerm(const GodunovSolidScalars& s, const Mat<D>& Si, const Mat<D>& Sj,
                                      const Vec<D>& xij) {
  const Mat<D> sigmaStar = totalStress<D>(s.Pstar, Mat<D>(0.5 * (Si + Sj)));
  const Vec<D> g = s.gradientFactor * xij;
  return {2.0 * (sigmaStar * g), g, 2.0 * sigmaStar};
}

template <int D>
SolidPairTerm<D> godunovSolidPair(const PairParticle<D>& i, const Mat<D>& Si, const PairParticle<D>& j,
                                  const Mat<D>& Sj, const Vec<D>& xij, const GaussianKernel<D>& kernel2, double h,
                                  const SchemeOptions& o, const LinearEos& eos) {
  return godunovSolidPairTerm<D>(godunovSolidScalars<D>(i, j, xij, kernel2, h, o, eos), Si, Sj, xij);
}

// Grid-scale shear damping for solids (Godunov SPH): the tangential traction jump rho c_T |dv_t| / 2
// of the acoustic shear Riemann problem (c_T = sqrt(mu / rho)), times alpha, applied to the part of
// the relative velocity that the two particles' linear reconstructions do not explain,
// dv = v_j - v_i + (L_i + L_j) x_ij / 2, projected normal to x_ij. It vanishes for every linear
// velocity field (rigid rotation included), so the smooth motion is not damped, and acts on the
// particle-scale shear noise that no elastic force resists (its SPH gradient is zero). With the
// plain pair weight g_ij = F x_ij (F < 0) the acceleration of i per unit m_j is
// -alpha rho c_T |x_ij| F dv_t, along dv_t; antisymmetric in (i, j), so momentum is conserved.
template <int D>
__attribute__((always_inline)) inline Vec<D> shearDampingAcceleration(const Vec<D>& vi, const Vec<D>& vj, const Mat<D>& Li, const Mat<D>& Lj,
                                const Vec<D>& xij, double gradientFactor, double rhoBar, double shearModulus,
                                double alpha) {
  const double r2 = xij.squaredNorm();
  if (r2 == 0.0) return Vec<D>::Zero();
  Vec<D> dv = vj - vi + 0.5 * ((Li + Lj) * xij);
  dv -= (dv.dot(xij) / r2) * xij;
  const double cT = std::sqrt(shearModulus / rhoBar);
  return (-alpha * rhoBar * cT * std::sqrt(r2) * gradientFactor) * dv;
}

// The pair-term form of the standard schemes from the stress factor M_ij: M_ij - Pi_ij I with
// the artificial viscosity where asked (§7.2), a_i = M g_ij, g_ij = grad_i W(x_ij, h).
template <int D>
SolidPairTerm<D> solidPairTermOfFactor(Mat<D> factor, const PairParticle<D>& i, const PairParticle<D>& j,
                                       const Vec<D>& xij, double r2, const GaussianKernel<D>& kernel,
                                       const SchemeOptions& o, const LinearEos& eos) {
  if (o.artificialViscosity)
    factor -= artificialViscosity<D>(i, j, xij, kernel.h(), eos.Cs, o.viscosityAlpha, o.viscosityBeta) *
              Mat<D>::Identity();
  const Vec<D> g = kernel.gradFactor(r2) * xij;
  return {factor * g, g, factor};
}

// Standard SPH for solids (§7; GMS01 eq. 9): a_i = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2
// + f_ij^n (R_i + R_j) - Pi_ij I) grad_i W(x_ij, h), R the tensor artificial stress
// (artificialStressTensor, zero unless Method::ArtificialStressSPH), f_ij = W(ds)/W(Delta p).
// Velocity gradient (GMS01): L_i = (1/rho_i) sum_j m_j (v_j - v_i) (x) grad_i W, g_ij = grad_i W(x_ij, h).
template <int D>
SolidPairTerm<D> standardSolidPair(const PairParticle<D>& i, const Mat<D>& Si, const Mat<D>& Ri,
                                   const PairParticle<D>& j, const Mat<D>& Sj, const Mat<D>& Rj, const Vec<D>& xij,
                                   const GaussianKernel<D>& kernel, const SchemeOptions& o, const LinearEos& eos) {
  const double r2 = xij.squaredNorm();
  Mat<D> factor = totalStress<D>(i.P, Si) / (i.rho * i.rho) + totalStress<D>(j.P, Sj) / (j.rho * j.rho);
  if (o.method == Method::ArtificialStressSPH) {
    const double f = kernel.W(r2) / kernel.W(o.initialSpacing * o.initialSpacing);
    factor += std::pow(f, o.artificialStressExponent) * (Ri + Rj);
  }
  return solidPairTermOfFactor<D>(factor, i, j, xij, r2, kernel, o, eos);
}

}  // namespace gsph
