// Pure pair mathematics of Godunov SPH: the interpolants of V = 1/rho along the pair axis and
// V^2_ij = <V(s)^2>, the mean over a 1-D Gaussian of variance h^2/4 centred on the pair
// midpoint (docs/equations.md §3; seed eqs. 3-6; I02 eqs. 2.29-2.35). Particle i sits at s = +ds/2,
// j at s = -ds/2. Gaussian moments: <s^2q> = (2q-1)!! (h^2/4)^q, odd moments vanish.
#pragma once
#include <array>

namespace gsph {

// The interpolant of V along the pair axis. The spec-level choice with `auto`, and the rule a run
// resolves it to, are InterpolationChoice and InterpolationRule (schemes/scheme_options.hpp).
enum class Interpolation { Linear, Cubic, Quintic };

// V and its first two derivatives along e_ij at one particle (docs/equations.md §2).
struct AxisState {
  double V = 0, dV = 0, d2V = 0;
};

// Polynomial V(s) = sum_k a[k] s^k, highest degree 5.
using AxisPolynomial = std::array<double, 6>;

// Linear: V = C s + D (seed eq. 4, 6).
inline AxisPolynomial linearInterpolant(double Vi, double Vj, double ds) {
  return {0.5 * (Vi + Vj), (Vi - Vj) / ds, 0, 0, 0, 0};
}

// Cubic Hermite through V, V' at both ends.
inline AxisPolynomial cubicInterpolant(const AxisState& i, const AxisState& j, double ds) {
  const double dV = i.V - j.V, sV = i.V + j.V, ddV = i.dV - j.dV, sdV = i.dV + j.dV;
  const double inv = 1.0 / ds, inv2 = inv * inv;  // one division per pair (it runs for every pair)
  const double A = (-2.0 * dV * inv + sdV) * inv2;
  const double B = 0.5 * ddV * inv;
  const double C = 1.5 * dV * inv - 0.25 * sdV;
  const double D = 0.5 * sV - 0.125 * ddV * ds;
  return {D, C, B, A, 0, 0};
}

// Quintic Hermite through V, V', V'' at both ends.
inline AxisPolynomial quinticInterpolant(const AxisState& i, const AxisState& j, double ds) {
  const double dV = i.V - j.V, sV = i.V + j.V, ddV = i.dV - j.dV, sdV = i.dV + j.dV;
  const double dd2V = i.d2V - j.d2V, sd2V = i.d2V + j.d2V;
  const double ds2 = ds * ds, ds3 = ds2 * ds, ds4 = ds3 * ds, ds5 = ds4 * ds;
  const double A = 6.0 * dV / ds5 - 3.0 * sdV / ds4 + 0.5 * dd2V / ds3;
  const double B = -0.5 * ddV / ds3 + 0.25 * sd2V / ds2;
  const double C = -5.0 * dV / ds3 + 2.5 * sdV / ds2 - 0.25 * dd2V / ds;
  const double D = 0.75 * ddV / ds - 0.125 * sd2V;
  const double E = 1.875 * dV / ds - 0.4375 * sdV + dd2V * ds / 32.0;
  const double F = 0.5 * sV - 5.0 * ddV * ds / 32.0 + sd2V * ds2 / 64.0;
  return {F, E, D, C, B, A};
}

// Gaussian moment <s^n> for variance sigma2 = h^2/4.
inline double gaussianMoment(int n, double sigma2) {
  if (n % 2) return 0.0;
  double m = 1.0;
  for (int q = 1; q <= n / 2; ++q) m *= (2 * q - 1) * sigma2;
  return m;
}

// Generic <V(s)^2> and <s V(s)^2> for any polynomial (reference for the closed forms).
inline double meanSquare(const AxisPolynomial& a, double h) {
  const double s2 = 0.25 * h * h;
  double sum = 0;
  for (int k = 0; k < 6; ++k)
    for (int l = 0; l < 6; ++l) sum += a[k] * a[l] * gaussianMoment(k + l, s2);
  return sum;
}
inline double firstMomentOfSquare(const AxisPolynomial& a, double h) {
  const double s2 = 0.25 * h * h;
  double sum = 0;
  for (int k = 0; k < 6; ++k)
    for (int l = 0; l < 6; ++l) sum += a[k] * a[l] * gaussianMoment(k + l + 1, s2);
  return sum;
}

// Closed forms of docs/equations.md §3.
inline double V2Linear(double Vi, double Vj, double ds, double h) {
  const double C = (Vi - Vj) / ds, D = 0.5 * (Vi + Vj);
  return 0.25 * C * C * h * h + D * D;  // seed eq. 5
}

inline double V2Cubic(const AxisState& i, const AxisState& j, double ds, double h) {
  const AxisPolynomial p = cubicInterpolant(i, j, ds);
  const double D = p[0], C = p[1], B = p[2], A = p[3];
  const double h2 = h * h, h4 = h2 * h2, h6 = h4 * h2;
  return (15.0 / 64.0) * h6 * A * A + (3.0 / 16.0) * h4 * (2 * A * C + B * B) + 0.25 * h2 * (2 * B * D + C * C) + D * D;
}

inline double V2Quintic(const AxisState& i, const AxisState& j, double ds, double h) {
  const AxisPolynomial p = quinticInterpolant(i, j, ds);
  const double F = p[0], E = p[1], D = p[2], C = p[3], B = p[4], A = p[5];
  const double h2 = h * h, h4 = h2 * h2, h6 = h4 * h2, h8 = h4 * h4, h10 = h8 * h2;
  return (945.0 / 1024.0) * h10 * A * A + (105.0 / 256.0) * h8 * (2 * A * C + B * B) +
         (15.0 / 64.0) * h6 * (2 * A * E + 2 * B * D + C * C) + (3.0 / 16.0) * h4 * (2 * B * F + 2 * C * E + D * D) +
         0.25 * h2 * (2 * D * F + E * E) + F * F;
}

// V^2_ij for an interpolation.
inline double V2ij(Interpolation interp, const AxisState& i, const AxisState& j, double ds, double h) {
  switch (interp) {
    case Interpolation::Cubic: return V2Cubic(i, j, ds, h);
    case Interpolation::Quintic: return V2Quintic(i, j, ds, h);
    case Interpolation::Linear: break;
  }
  return V2Linear(i.V, j.V, ds, h);
}

// Whether the spline V(s) goes negative on the pair segment -ds/2 <= s <= ds/2 (docs/equations.md
// §3, "Positivity"), for V_i, V_j > 0. With t = (s + ds/2)/ds from j to i, the Hermite spline has
// the Bernstein coefficients b_0 = V_j, b_n = V_i and, from V' and V'' at the ends (n = 3 or 5),
//   cubic:   b_1 = V_j + ds V'_j/3,                 b_2 = V_i - ds V'_i/3,
//   quintic: b_1 = V_j + ds V'_j/5, b_2 = V_j + 2 ds V'_j/5 + ds^2 V''_j/20, and their mirror;
// V >= min b_k on the segment (convex hull). Only where some b_k < 0 is the polynomial searched by
// de Casteljau halving (the values at the halving points are the spline's own).
struct BernsteinCoefficients {
  std::array<double, 6> b{};
  int degree = 0;
};
inline BernsteinCoefficients splineBernstein(Interpolation interp, const AxisState& i, const AxisState& j, double ds) {
  BernsteinCoefficients c;
  if (interp == Interpolation::Cubic) {
    c.degree = 3;
    c.b = {j.V, j.V + ds * j.dV / 3.0, i.V - ds * i.dV / 3.0, i.V, 0, 0};
  } else if (interp == Interpolation::Quintic) {
    c.degree = 5;
    const double ds2 = ds * ds;
    c.b = {j.V, j.V + ds * j.dV / 5.0, j.V + 2.0 * ds * j.dV / 5.0 + ds2 * j.d2V / 20.0,
           i.V - 2.0 * ds * i.dV / 5.0 + ds2 * i.d2V / 20.0, i.V - ds * i.dV / 5.0, i.V};
  }
  return c;
}
// The search below b_k < 0; depth 24 resolves the segment to 6e-8 of ds, where the control
// polygon lies within (6e-8)^2 of the spline relative to its second difference.
inline bool bernsteinGoesNegative(const std::array<double, 6>& b, int degree, int depth = 24) {
  double lowest = b[0];
  for (int k = 1; k <= degree; ++k) lowest = lowest < b[k] ? lowest : b[k];
  if (lowest >= 0.0) return false;
  if (b[0] < 0.0 || b[degree] < 0.0) return true;
  if (depth == 0) return false;
  std::array<double, 6> left{}, right{}, w = b;
  for (int r = 0; r <= degree; ++r) {  // de Casteljau at t = 1/2
    left[r] = w[0];
    right[degree - r] = w[degree - r];
    for (int k = 0; k < degree - r; ++k) w[k] = 0.5 * (w[k] + w[k + 1]);
  }
  return bernsteinGoesNegative(left, degree, depth - 1) || bernsteinGoesNegative(right, degree, depth - 1);
}
inline bool splineVolumeGoesNegative(Interpolation interp, const AxisState& i, const AxisState& j, double ds) {
  if (interp == Interpolation::Linear) return false;  // between two positive values
  const BernsteinCoefficients c = splineBernstein(interp, i, j, ds);
  return bernsteinGoesNegative(c.b, c.degree);
}

// Interface position s* = <s V^2> / V^2 (docs/equations.md §3), for second-order states and S*.
inline double interfacePosition(const AxisPolynomial& a, double h) { return firstMomentOfSquare(a, h) / meanSquare(a, h); }

}  // namespace gsph
