// V^2_ij closed forms against quadrature of the integral (seed eq. 3) and the Hermite end conditions.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gsph/schemes/godunov_pair.hpp"

namespace gsph {
namespace {

double evalPoly(const AxisPolynomial& a, double s, int derivative = 0) {
  double sum = 0;
  for (int k = derivative; k < 6; ++k) {
    double c = a[k];
    for (int q = 0; q < derivative; ++q) c *= (k - q);
    sum += c * std::pow(s, k - derivative);
  }
  return sum;
}

// Seed eq. 3: int sqrt(2)/(h sqrt(pi)) V(s)^2 exp(-2 s^2/h^2) ds, composite Simpson on [-10h, 10h].
double quadratureV2(const AxisPolynomial& a, double h) {
  const int n = 20000;
  const double L = 10 * h, ds = 2 * L / n;
  double sum = 0;
  for (int q = 0; q <= n; ++q) {
    const double s = -L + q * ds;
    const double w = (q == 0 || q == n) ? 1 : (q % 2 ? 4 : 2);
    const double V = evalPoly(a, s);
    sum += w * V * V * std::sqrt(2.0) / (h * std::sqrt(M_PI)) * std::exp(-2 * s * s / (h * h));
  }
  return sum * ds / 3;
}

struct RandomPair {
  AxisState i, j;
  double ds, h;
};

RandomPair randomPair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  RandomPair p;
  p.h = 0.5 + 0.5 * (U(rng) + 1);
  p.ds = p.h * (0.3 + 1.2 * (U(rng) + 1));
  p.i = {1.0 + 0.3 * U(rng), 0.5 * U(rng), 0.5 * U(rng)};
  p.j = {1.0 + 0.3 * U(rng), 0.5 * U(rng), 0.5 * U(rng)};
  return p;
}

TEST(GodunovPair, HermiteInterpolantsReproduceEndValues) {
  std::mt19937_64 rng(7);
  for (int t = 0; t < 100; ++t) {
    const RandomPair p = randomPair(rng);
    const double si = 0.5 * p.ds, sj = -0.5 * p.ds;
    const AxisPolynomial lin = linearInterpolant(p.i.V, p.j.V, p.ds);
    EXPECT_NEAR(evalPoly(lin, si), p.i.V, 1e-13);
    EXPECT_NEAR(evalPoly(lin, sj), p.j.V, 1e-13);
    const AxisPolynomial cub = cubicInterpolant(p.i, p.j, p.ds);
    EXPECT_NEAR(evalPoly(cub, si), p.i.V, 1e-12);
    EXPECT_NEAR(evalPoly(cub, sj), p.j.V, 1e-12);
    EXPECT_NEAR(evalPoly(cub, si, 1), p.i.dV, 1e-12);
    EXPECT_NEAR(evalPoly(cub, sj, 1), p.j.dV, 1e-12);
    const AxisPolynomial qui = quinticInterpolant(p.i, p.j, p.ds);
    EXPECT_NEAR(evalPoly(qui, si), p.i.V, 1e-11);
    EXPECT_NEAR(evalPoly(qui, sj), p.j.V, 1e-11);
    EXPECT_NEAR(evalPoly(qui, si, 1), p.i.dV, 1e-11);
    EXPECT_NEAR(evalPoly(qui, sj, 1), p.j.dV, 1e-11);
    EXPECT_NEAR(evalPoly(qui, si, 2), p.i.d2V, 1e-10);
    EXPECT_NEAR(evalPoly(qui, sj, 2), p.j.d2V, 1e-10);
  }
}

TEST(GodunovPair, V2ClosedFormsMatchQuadrature) {
  std::mt19937_64 rng(11);
  for (int t = 0; t < 50; ++t) {
    const RandomPair p = randomPair(rng);
    const double lin = V2Linear(p.i.V, p.j.V, p.ds, p.h);
    EXPECT_NEAR(lin / quadratureV2(linearInterpolant(p.i.V, p.j.V, p.ds), p.h), 1.0, 1e-10);
    const double cub = V2Cubic(p.i, p.j, p.ds, p.h);
    EXPECT_NEAR(cub / quadratureV2(cubicInterpolant(p.i, p.j, p.ds), p.h), 1.0, 1e-10);
    const double qui = V2Quintic(p.i, p.j, p.ds, p.h);
    EXPECT_NEAR(qui / quadratureV2(quinticInterpolant(p.i, p.j, p.ds), p.h), 1.0, 1e-10);
    // The generic moment sum agrees with the closed forms.
    EXPECT_NEAR(meanSquare(quinticInterpolant(p.i, p.j, p.ds), p.h) / qui, 1.0, 1e-12);
  }
}

TEST(GodunovPair, V2IsSymmetricUnderExchange) {
  // Swapping i and j mirrors s and flips the sign of V' along the axis.
  std::mt19937_64 rng(3);
  for (int t = 0; t < 50; ++t) {
    const RandomPair p = randomPair(rng);
    const AxisState mi{p.i.V, -p.i.dV, p.i.d2V}, mj{p.j.V, -p.j.dV, p.j.d2V};
    EXPECT_NEAR(V2Cubic(p.i, p.j, p.ds, p.h), V2Cubic(mj, mi, p.ds, p.h), 1e-13);
    EXPECT_NEAR(V2Quintic(p.i, p.j, p.ds, p.h), V2Quintic(mj, mi, p.ds, p.h), 1e-12);
  }
}

TEST(GodunovPair, UniformStateGivesV2EqualsVSquaredAndMidpointInterface) {
  const AxisState s{0.8, 0, 0};
  EXPECT_DOUBLE_EQ(V2Linear(0.8, 0.8, 1.0, 1.0), 0.64);
  EXPECT_NEAR(V2Cubic(s, s, 1.0, 1.0), 0.64, 1e-15);
  EXPECT_NEAR(V2Quintic(s, s, 1.0, 1.0), 0.64, 1e-15);
  EXPECT_NEAR(interfacePosition(quinticInterpolant(s, s, 1.0), 1.0), 0.0, 1e-15);
}

}  // namespace
}  // namespace gsph
