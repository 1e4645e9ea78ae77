// Positivity of the spline V(s) on the pair (docs/equations.md (3.11)): the Bernstein test against
// brute-force sampling of the Hermite polynomial, and the pair state's fallback to linear V.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "gsph/schemes/godunov_pair.hpp"
#include "gsph/schemes/pair_forces.hpp"
#include "polynomial_support.hpp"

namespace gsph {
namespace {

// Smallest V on [-ds/2, ds/2] by sampling 20 001 points, and the spline's scale there.
double sampledMinimum(const AxisPolynomial& a, double ds) {
  double lowest = INFINITY;
  for (int q = 0; q <= 20000; ++q) lowest = std::min(lowest, evaluatePolynomial(a, -0.5 * ds + ds * q / 20000.0));
  return lowest;
}

AxisPolynomial interpolant(Interpolation interp, const AxisState& i, const AxisState& j, double ds) {
  return interp == Interpolation::Cubic ? cubicInterpolant(i, j, ds) : quinticInterpolant(i, j, ds);
}

TEST(SplinePositivity, BernsteinCoefficientsAreTheHermiteSplines) {
  // The control polygon's end points and end slopes are those of the spline (t = (s + ds/2)/ds).
  const AxisState i{0.8, -1.7, 2.3}, j{1.3, 0.9, -4.1};
  const double ds = 0.9;
  for (const Interpolation interp : {Interpolation::Cubic, Interpolation::Quintic}) {
    const BernsteinCoefficients c = splineBernstein(interp, i, j, ds);
    const AxisPolynomial a = interpolant(interp, i, j, ds);
    // The Bernstein form evaluated at t, against the power form at s.
    for (const double t : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      double b[6];
      std::copy(c.b.begin(), c.b.begin() + c.degree + 1, b);
      for (int r = 1; r <= c.degree; ++r)
        for (int k = 0; k + r <= c.degree; ++k) b[k] = (1 - t) * b[k] + t * b[k + 1];
      EXPECT_NEAR(b[0], evaluatePolynomial(a, -0.5 * ds + t * ds), 1e-12) << "degree " << c.degree << " t " << t;
    }
  }
}

TEST(SplinePositivity, AgreesWithSamplingOnRandomPairs) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> U(-1, 1);
  int negatives = 0, positives = 0, undecided = 0;
  for (int t = 0; t < 20000; ++t) {
    const double ds = 0.5 + 0.5 * (U(rng) + 1);
    // Slopes up to 4 V / ds: some splines dip below zero, most do not.
    const AxisState i{1.0 + 0.5 * U(rng), 4.0 * U(rng) / ds, 20.0 * U(rng) / (ds * ds)};
    const AxisState j{1.0 + 0.5 * U(rng), 4.0 * U(rng) / ds, 20.0 * U(rng) / (ds * ds)};
    for (const Interpolation interp : {Interpolation::Cubic, Interpolation::Quintic}) {
      const double lowest = sampledMinimum(interpolant(interp, i, j, ds), ds);
      const bool negative = splineVolumeGoesNegative(interp, i, j, ds);
      // Sampling resolves ds / 20000: within 1e-6 of zero the two may disagree.
      if (lowest < -1e-6) {
        EXPECT_TRUE(negative) << "sampled minimum " << lowest;
        ++negatives;
      } else if (lowest > 1e-6) {
        EXPECT_FALSE(negative) << "sampled minimum " << lowest;
        ++positives;
      } else {
        ++undecided;
      }
    }
  }
  EXPECT_GT(negatives, 1000);  // both outcomes well represented
  EXPECT_GT(positives, 1000);
  EXPECT_LT(undecided, 20);
}

TEST(SplinePositivity, NegativeControlPointAloneDoesNotCount) {
  // Quintic with V' = 0 and V'' > 0 at both ends: every b_k >= 0, kept at once.
  EXPECT_FALSE(splineVolumeGoesNegative(Interpolation::Quintic, {1.0, 0.0, 3.0}, {1.0, 0.0, 3.0}, 1.0));
  // Cubic with b_1 = 1 - 3.6/3 < 0 whose values stay positive: the halving search keeps it.
  const AxisState i{1.0, 0.0, 0.0}, j{1.0, -3.6, 0.0};
  ASSERT_LT(splineBernstein(Interpolation::Cubic, i, j, 1.0).b[1], 0.0);
  ASSERT_GT(sampledMinimum(cubicInterpolant(i, j, 1.0), 1.0), 0.3);
  EXPECT_FALSE(splineVolumeGoesNegative(Interpolation::Cubic, i, j, 1.0));
  // A steeper slope takes it below zero.
  const AxisState steep{1.0, -9.0, 0.0};
  ASSERT_LT(sampledMinimum(cubicInterpolant(i, steep, 1.0), 1.0), 0.0);
  EXPECT_TRUE(splineVolumeGoesNegative(Interpolation::Cubic, i, steep, 1.0));
  EXPECT_FALSE(splineVolumeGoesNegative(Interpolation::Linear, i, steep, 1.0));
}

TEST(SplinePositivity, PairStateFallsBackToLinearWhereVGoesNegative) {
  SchemeOptions o;
  o.method = Method::GodunovSPH;
  o.interfacePressure = InterfacePressure::Mean;
  o.interpolation = {Interpolation::Cubic, Interpolation::Cubic, false};
  const LinearEos eos{1.0, 1.0};
  const double h = 1.0;
  const Vec<1> x{1.0};  // x_i - x_j: e = +1, s from j to i
  // i has a steep gradient of V pointing into the pair: V(s) dips below zero near i.
  const PairParticle<1> i = makePairParticle<1>(Vec<1>{0.0}, 1.0, eos.pressure(1.0), Vec<1>{9.0}, Mat<1>::Zero());
  const PairParticle<1> j = makePairParticle<1>(Vec<1>{0.0}, 1.0, eos.pressure(1.0), Vec<1>{0.0}, Mat<1>::Zero());
  const AxisState si{i.V, 9.0, 0.0}, sj{j.V, 0.0, 0.0};
  ASSERT_LT(sampledMinimum(cubicInterpolant(si, sj, 1.0), 1.0), -0.1);
  const GodunovPairDetail g = godunovPairState<1>(i, j, x, 1.0, h, o, eos);
  EXPECT_TRUE(g.negativeVolume);
  EXPECT_EQ(g.used, Interpolation::Linear);
  EXPECT_EQ(g.V2, V2Linear(i.V, j.V, 1.0, h));
  // The same pair with a gentle gradient keeps the cubic.
  const PairParticle<1> k = makePairParticle<1>(Vec<1>{0.0}, 1.0, eos.pressure(1.0), Vec<1>{0.3}, Mat<1>::Zero());
  const GodunovPairDetail gk = godunovPairState<1>(k, j, x, 1.0, h, o, eos);
  EXPECT_FALSE(gk.negativeVolume);
  EXPECT_EQ(gk.used, Interpolation::Cubic);
  EXPECT_EQ(gk.V2, V2Cubic({k.V, 0.3, 0.0}, sj, 1.0, h));
}

}  // namespace
}  // namespace gsph
