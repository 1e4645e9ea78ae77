// Robust path of the Riemann solver (docs/equations.md (4.7), (4.8)): extreme states against an
// independent bisection on the wave-curve equation, and bit-identity with the plain Newton
// iteration (4.4) wherever that converges.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>

#include "gsph/riemann/pair_check.hpp"
#include "gsph/riemann/riemann_solver.hpp"

namespace gsph {
namespace {

// A verbatim copy of riemannLogDensity as it was before the robust path (Newton from the
// two-rarefaction guess, at most 50 steps, stop below 1e-9): the reference for bit-identity.
double legacyLogDensity(double yL, double uL, double yR, double uR, double Cs, int* iterations = nullptr) {
  const double du = (uL - uR) * (1.0 / Cs);
  double y = 0.5 * (yL + yR + du);
  int it = 0;
  if (y > std::min(yL, yR)) {
    for (; it < 50; ++it) {
      double F = -du, dF = 0;
      for (const double z : {y - yL, y - yR}) {
        if (z <= 0.0) {
          F += z;
          dF += 1.0;
        } else {
          double gz, dgz;
          shockCurve(z, gz, dgz);
          F += gz;
          dF += dgz;
        }
      }
      const double step = F / dF;
      y -= step;
      if (std::abs(step) < 1e-9) break;
    }
  }
  if (iterations) *iterations = it;
  return y;
}

// Velocity change across the K wave at rho* = e^x, from the jump conditions alone (long double):
// mass and momentum conservation across a shock give the Lagrangian mass flux
// W^2 = (P* - P_K)/(1/rho_K - 1/rho*) = Cs^2 rho_K rho*, and |u* - u_K| = (P* - P_K)/W =
// Cs (rho* - rho_K)/sqrt(rho_K rho*); across a rarefaction du = Cs dln rho (the invariant
// u -+ Cs ln rho). Positive for compression.
long double waveVelocityChange(long double x, long double rhoK, long double Cs) {
  const long double rho = std::exp(x);
  if (rho > rhoK) return Cs * (rho - rhoK) / std::sqrt(rhoK * rho);
  return Cs * (x - std::log(rhoK));
}

struct Reference {
  long double y;      // ln rho*
  long double slope;  // d/dy of f_L + f_R, in units of Cs
};

// f_L(rho*) + f_R(rho*) + u_R - u_L = 0 by bisection in x = ln rho* (f increasing in x). Bracket:
// with |du| = |u_L - u_R|/Cs, at x = min y_K - |du| - 1 both waves are rarefactions and the sum is
// below -2(|du| + 1) + |du| Cs < 0; at max y_K + |du| + 1 both are shocks and, as 2 sinh(z/2) >= z,
// the sum exceeds (|du| + 2) Cs > 0. Bisect until the bracket is below 1e-16 (1 + |x|): 1e-16
// relative in rho* where |x| <= 1, four orders below the 1e-12 checked.
Reference bisectStarDensity(double rhoL, double uL, double rhoR, double uR, double Cs) {
  const long double yL = std::log(static_cast<long double>(rhoL)), yR = std::log(static_cast<long double>(rhoR));
  const long double du = (static_cast<long double>(uL) - uR) / Cs;
  auto f = [&](long double x) {
    return waveVelocityChange(x, rhoL, Cs) + waveVelocityChange(x, rhoR, Cs) + (static_cast<long double>(uR) - uL);
  };
  long double lo = std::min(yL, yR) - std::abs(du) - 1, hi = std::max(yL, yR) + std::abs(du) + 1;
  EXPECT_LT(f(lo), 0);
  EXPECT_GT(f(hi), 0);
  while (hi - lo > 1e-16L * (1 + std::abs(hi))) {
    const long double mid = 0.5L * (lo + hi);
    (f(mid) > 0 ? hi : lo) = mid;
  }
  const long double y = 0.5L * (lo + hi);
  auto dg = [](long double z) { return z <= 0 ? 1.0L : std::cosh(0.5L * z); };
  return {y, dg(y - yL) + dg(y - yR)};
}

struct RandomState {
  double rhoL, uL, rhoR, uR, Cs;
};

// |u_L - u_R|/Cs log-uniform in [1e-4, maxDu] with either sign, rho_R/rho_L log-uniform in
// [1/maxRatio, maxRatio], rho_L log-uniform in [1e-3, 1e3], Cs in [0.1, 100].
RandomState randomState(std::mt19937_64& rng, double maxDu, double maxRatio) {
  std::uniform_real_distribution<double> U(0, 1);
  auto logUniform = [&](double a, double b) { return a * std::pow(b / a, U(rng)); };
  RandomState s;
  s.Cs = logUniform(0.1, 100);
  s.rhoL = logUniform(1e-3, 1e3);
  s.rhoR = s.rhoL * logUniform(1.0 / maxRatio, maxRatio);
  s.uR = s.Cs * (2 * U(rng) - 1);
  const double du = logUniform(1e-4, maxDu) * (U(rng) < 0.5 ? -1 : 1);
  s.uL = s.uR + du * s.Cs;
  return s;
}

TEST(RiemannRobust, ExtremeStatesMatchBisectionOnTheWaveCurves) {
  // ln rho*, rho* and u* of 1e5 random states, |u_L - u_R|/Cs up to 1e4, rho_R/rho_L up to 1e6^+-1.
  std::mt19937_64 rng(2026);
  const double eps = std::numeric_limits<double>::epsilon();
  int robust = 0, legacyWrong = 0;
  for (int t = 0; t < 100000; ++t) {
    const RandomState s = randomState(rng, 1e4, 1e6);
    const double yL = std::log(s.rhoL), yR = std::log(s.rhoR);
    int it = 0;
    const double y = riemannLogDensity(yL, s.uL, yR, s.uR, s.Cs, &it);
    const Reference ref = bisectStarDensity(s.rhoL, s.uL, s.rhoR, s.uR, s.Cs);
    // 1e-12 in ln rho* is 1e-12 relative in rho*. On top, what double input carries: du =
    // (u_L - u_R)(1/Cs) rounded twice (2 eps |du|, moving y* by that over F' = dF/dy) and one
    // rounding each of y_L, y_R and y* (at most 1 ulp each, each moving y* by at most itself).
    const double du = (s.uL - s.uR) / s.Cs;
    const double tol =
        1e-12 + 2 * eps * (std::abs(du) / static_cast<double>(ref.slope) + std::abs(yL) + std::abs(yR) + std::abs(y));
    ASSERT_NE(it, kRiemannFailed) << t;
    ASSERT_NEAR(y, static_cast<double>(ref.y), tol)
        << "state " << t << ": rho " << s.rhoL << ", " << s.rhoR << " du " << du << " iterations " << it;
    // The public solution: rho* relative to the reference, and u* = u_L - f_L(rho*) from the jump
    // conditions. An error dy in ln rho* moves u* by Cs g'(y* - y_K) dy on each side (g' = 1 or
    // cosh(z/2), (4.3)); u* = (u_L - Cs g_L + u_R + Cs g_R)/2 adds a few roundings of |u_L|, |u_R|
    // and of the wave jumps Cs |g_K|.
    const RiemannSolution sol = solveRiemann({s.rhoL, s.uL}, {s.rhoR, s.uR}, s.Cs);
    ASSERT_TRUE(sol.converged) << t;
    // rho* itself where it is a normal double (receding states reach e^-5000, beyond any double).
    if (std::abs(ref.y) < 700) {
      ASSERT_NEAR(sol.rho / static_cast<double>(std::exp(ref.y)), 1.0, tol + 2 * eps) << "state " << t;
    }
    const long double uStar = s.uL - waveVelocityChange(ref.y, s.rhoL, s.Cs);
    const double gPrime = std::max(ref.y > yL ? std::cosh(0.5 * static_cast<double>(ref.y - yL)) : 1.0,
                                   ref.y > yR ? std::cosh(0.5 * static_cast<double>(ref.y - yR)) : 1.0);
    const double jumps = std::abs(static_cast<double>(waveVelocityChange(ref.y, s.rhoL, s.Cs))) +
                         std::abs(static_cast<double>(waveVelocityChange(ref.y, s.rhoR, s.Cs)));
    const double uTol = s.Cs * gPrime * tol + 8 * eps * (std::abs(s.uL) + std::abs(s.uR) + jumps);
    ASSERT_NEAR(sol.u, static_cast<double>(uStar), uTol) << "state " << t << ": du " << du;
    if (it > kRiemannNewtonLimit) ++robust;
    const double old = legacyLogDensity(yL, s.uL, yR, s.uR, s.Cs);
    if (!(std::abs(old - static_cast<double>(ref.y)) <= tol)) ++legacyWrong;
  }
  std::printf("robust path taken for %d of 1e5 states; the plain iteration was wrong for %d\n", robust, legacyWrong);
  // The sample reaches the regime where the plain iteration fails (|du| > ~200 colliding): about
  // a quarter of the log-uniform |du| range is above 200 and half of that collides.
  EXPECT_GT(robust, 5000);
  EXPECT_GT(legacyWrong, 5000);
}

TEST(RiemannRobust, NormalRegimeIsBitIdenticalToThePlainIteration) {
  std::mt19937_64 rng(7);
  for (int t = 0; t < 100000; ++t) {
    const RandomState s = randomState(rng, 10, 10);
    const double yL = std::log(s.rhoL), yR = std::log(s.rhoR);
    int it = 0, itOld = 0;
    const double y = riemannLogDensity(yL, s.uL, yR, s.uR, s.Cs, &it);
    const double old = legacyLogDensity(yL, s.uL, yR, s.uR, s.Cs, &itOld);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(y), std::bit_cast<std::uint64_t>(old)) << t;
    ASSERT_EQ(it, itOld) << t;
    ASSERT_LT(it, kRiemannNewtonLimit) << t;
  }
}

TEST(RiemannRobust, EveryStateThePlainIterationSolvesKeepsItsBits) {
  // Over the whole extreme range: wherever the plain loop stopped by its rule, the result is its own.
  std::mt19937_64 rng(99);
  int kept = 0;
  for (int t = 0; t < 100000; ++t) {
    const RandomState s = randomState(rng, 1e4, 1e6);
    const double yL = std::log(s.rhoL), yR = std::log(s.rhoR);
    int it = 0, itOld = 0;
    const double y = riemannLogDensity(yL, s.uL, yR, s.uR, s.Cs, &it);
    const double old = legacyLogDensity(yL, s.uL, yR, s.uR, s.Cs, &itOld);
    if (itOld < 50) {
      ++kept;
      ASSERT_EQ(std::bit_cast<std::uint64_t>(y), std::bit_cast<std::uint64_t>(old)) << t;
      ASSERT_EQ(it, itOld);
    } else {
      ASSERT_GT(it, kRiemannNewtonLimit) << t;
    }
  }
  EXPECT_GT(kept, 50000);
}

TEST(RiemannRobust, ThePlainIterationFailsWhereTheRobustPathTakesOver) {
  // Equal densities colliding at du: two shocks, y* = y + 2 asinh(du/4) exactly ((4.7), d = 0).
  for (double du : {300.0, 2000.0, 1e5, 1e300}) {
    int itOld = 0, it = 0;
    const double old = legacyLogDensity(0.0, 0.5 * du, 0.0, -0.5 * du, 1.0, &itOld);
    const double y = riemannLogDensity(0.0, 0.5 * du, 0.0, -0.5 * du, 1.0, &it);
    EXPECT_EQ(itOld, 50) << du;
    EXPECT_FALSE(std::abs(old - 2 * std::asinh(du / 4)) < 1e-6) << du;  // wrong or NaN
    EXPECT_NEAR(y, 2 * std::asinh(du / 4), 1e-13 * y) << du;
    EXPECT_GT(it, kRiemannNewtonLimit);
  }
}

TEST(RiemannRobust, HugeDensityRatiosConvergeThroughTheMixedWave) {
  // rho_R / rho_L = e^600 at rest: a shock into L and a rarefaction into R with z = y* - y_L
  // solving 2 sinh(z/2) + z = 600 (the plain iteration steps down ~2 per step from z = 300).
  int it = 0;
  const double y = riemannLogDensity(0.0, 0.0, 600.0, 0.0, 1.0, &it);
  ASSERT_NE(it, kRiemannFailed);
  EXPECT_GT(it, kRiemannNewtonLimit);
  EXPECT_NEAR(2 * std::sinh(0.5 * y) + y, 600.0, 1e-12 * 600);
}

TEST(RiemannRobust, NonFiniteInputIsReportedNotSolved) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  int it = 0;
  EXPECT_TRUE(std::isnan(riemannLogDensity(0.0, inf, 0.0, 0.0, 1.0, &it)));
  EXPECT_EQ(it, kRiemannFailed);
  EXPECT_FALSE(solveRiemannLog(0.0, inf, 0.0, 0.0, 1.0).converged);
  EXPECT_FALSE(solveRiemannLog(nan, 0.0, 0.0, 0.0, 1.0).converged);
  EXPECT_FALSE(solveRiemann({1.0, 0.0}, {1.0, 0.0}, 0.0).converged);  // Cs = 0: du = 0/0
  EXPECT_TRUE(solveRiemann({1.0, 0.3}, {2.0, -0.1}, 1.0).converged);
}

TEST(RiemannRobust, PairProblemNamesTheCause) {
  EXPECT_EQ(riemannPairProblem(1.0, 0.1, 1.2, -0.1, 1.0, 0.01), "");
  EXPECT_EQ(riemannPairProblem(1.0, 1e4, 1.0, -1e4, 1.0, 0.01), "");  // extreme but solvable
  EXPECT_NE(riemannPairProblem(1.0, 0.1, 1.2, -0.1, 1.0, 0.0).find("coincident"), std::string::npos);
  EXPECT_NE(riemannPairProblem(-1.0, 0.1, 1.2, -0.1, 1.0, 0.01).find("density"), std::string::npos);
  EXPECT_NE(riemannPairProblem(1.0, 0.1, 1.2, -0.1, 1.0, std::nan("")).find("distance"), std::string::npos);
  EXPECT_NE(riemannPairProblem(1.0, std::nan(""), 1.2, -0.1, 1.0, 0.01).find("velocity"), std::string::npos);
  EXPECT_NE(riemannPairProblem(1.0, 0.1, 1.2, -0.1, 0.0, 0.01).find("Cs"), std::string::npos);
  // rho* = e^(2 asinh(1e300/4)) ~ 1e600 is not a double.
  EXPECT_NE(riemannPairProblem(1.0, 5e299, 1.0, -5e299, 1.0, 0.01).find("overflows"), std::string::npos);
}

TEST(RiemannRobust, FailedPairIsFoundAmongTheNeighbours) {
  // Four particles on a periodic line: 0-1 regular, 2 on top of 1, 3 with a NaN velocity.
  ParticleSet<1> p;
  for (double x : {0.1, 0.2, 0.2, 0.3}) p.x.push_back(Vec<1>(x));
  for (double v : {0.0, 0.5, -0.5, 0.0}) p.v.push_back(Vec<1>(v));
  p.rho = {1.0, 1.1, 0.9, 1.0};
  Box<1> box;
  box.periodic[0] = true;
  const std::vector<std::size_t> all = {0, 1, 2, 3};
  EXPECT_FALSE(findFailedRiemannPair<1>(p, box, 0, std::vector<std::size_t>{1}, 1.0).has_value());
  // Coincident pairs have no axis and get no force in the pair pass: not a failed Riemann problem.
  EXPECT_FALSE(findFailedRiemannPair<1>(p, box, 1, all, 1.0).has_value());
  p.v[3][0] = std::nan("");
  const auto bad = findFailedRiemannPair<1>(p, box, 0, std::vector<std::size_t>{1, 3}, 1.0);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->j, 3u);
  EXPECT_NE(bad->reason.find("velocity"), std::string::npos);
}

}  // namespace
}  // namespace gsph
