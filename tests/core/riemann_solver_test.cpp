// Exact Riemann solver for P = Cs^2 (rho - rho0) (docs/equations.md §4).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gsph/riemann/riemann_solver.hpp"

namespace gsph {
namespace {

// Independent check of a solution from the jump relations: across a shock the mass flux is
// W = Cs sqrt(rho_K rho*) and u* - u_K = -+ (P* - P_K)/W; across a rarefaction u* = u_K -+ Cs ln(rho*/rho_K).
double starVelocityFrom(const RiemannState& K, double rhoStar, double Cs, double sign) {
  if (rhoStar > K.rho) {
    const double W = Cs * std::sqrt(K.rho * rhoStar);
    return K.u - sign * Cs * Cs * (rhoStar - K.rho) / W;
  }
  return K.u - sign * Cs * std::log(rhoStar / K.rho);
}

TEST(RiemannSolver, SatisfiesShockAndRarefactionRelations) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-1, 1);
  const double Cs = 1.3;
  for (int t = 0; t < 1000; ++t) {
    const RiemannState L{1 + 0.8 * U(rng), 2 * U(rng)}, R{1 + 0.8 * U(rng), 2 * U(rng)};
    const RiemannSolution s = solveRiemann(L, R, Cs);
    ASSERT_GT(s.rho, 0);
    EXPECT_NEAR(starVelocityFrom(L, s.rho, Cs, +1), s.u, 1e-12);
    EXPECT_NEAR(starVelocityFrom(R, s.rho, Cs, -1), s.u, 1e-12);
    EXPECT_LT(s.iterations, 20);
  }
}

TEST(RiemannSolver, EqualStatesReturnTheState) {
  const RiemannSolution s = solveRiemann({1.7, 0.3}, {1.7, 0.3}, 2.0);
  EXPECT_NEAR(s.rho, 1.7, 1e-14);
  EXPECT_NEAR(s.u, 0.3, 1e-14);
}

TEST(RiemannSolver, MirrorStatesGiveZeroVelocity) {
  // Equal densities, opposite velocities: u* = 0 by symmetry, compression raises rho*.
  const RiemannSolution s = solveRiemann({1.2, 0.4}, {1.2, -0.4}, 1.0);
  EXPECT_NEAR(s.u, 0.0, 1e-14);
  EXPECT_GT(s.rho, 1.2);
  const RiemannSolution r = solveRiemann({1.2, -0.4}, {1.2, 0.4}, 1.0);
  EXPECT_NEAR(r.u, 0.0, 1e-14);
  EXPECT_LT(r.rho, 1.2);
}

TEST(RiemannSolver, StatesAtRestGiveMeanPressureToSecondOrder) {
  // u_L = u_R: P* - (P_L + P_R)/2 = O(delta^2) for rho_{L,R} = 1 +- delta (acoustic limit).
  const double Cs = 1.0;
  double previous = 0;
  for (double delta : {1e-2, 5e-3, 2.5e-3}) {
    const RiemannSolution s = solveRiemann({1 - delta, 0.0}, {1 + delta, 0.0}, Cs);
    const double err = std::abs(Cs * Cs * (s.rho - 1.0));  // P* - mean pressure (rho0 cancels)
    if (previous > 0) {
      EXPECT_NEAR(previous / err, 4.0, 0.05);
    }
    previous = err;
    EXPECT_LT(err, delta * delta);
  }
}

TEST(RiemannSolver, ClosedFormsAgreeWithIteration) {
  const double Cs = 1.0;
  // Two rarefactions (receding states).
  const RiemannState L1{1.0, -0.3}, R1{1.1, 0.4};
  EXPECT_NEAR(solveRiemann(L1, R1, Cs).rho, twoRarefactionDensity(L1, R1, Cs), 1e-14);
  // Two shocks (colliding states): the iteration agrees with the quadratic in sqrt(rho*).
  const RiemannState L2{1.0, 0.5}, R2{1.1, -0.6};
  const RiemannSolution s2 = solveRiemann(L2, R2, Cs);
  EXPECT_NEAR(s2.rho, twoShockDensity(L2, R2, Cs), 1e-13);
  EXPECT_GT(s2.rho, 1.1);
  // Mixed case: shock into the denser side is not a closed form; check it sits between both.
  const RiemannState L3{1.0, 0.1}, R3{1.5, 0.1};
  const RiemannSolution s3 = solveRiemann(L3, R3, Cs);
  EXPECT_GT(s3.rho, 1.0);
  EXPECT_LT(s3.rho, 1.5);
  EXPECT_NEAR(starVelocityFrom(L3, s3.rho, Cs, +1), starVelocityFrom(R3, s3.rho, Cs, -1), 1e-13);
}

TEST(RiemannSolver, SeriesBranchesMatchTheLibraryFunctions) {
  // expm1Small and shockCurve switch to Taylor series below 1/16: both sides of the switch agree
  // with libm to a few ulp, relative.
  for (double d = -0.08; d <= 0.08; d += 1.37e-4) {
    const double ref = std::expm1(d);
    EXPECT_NEAR(expm1Small(d), ref, 4e-16 * std::abs(ref)) << d;
  }
  for (double z = 1e-9; z <= 0.08; z *= 1.05) {
    double gz, dgz;
    shockCurve(z, gz, dgz);
    EXPECT_NEAR(gz, 2.0 * std::sinh(0.5 * z), 4e-16 * gz) << z;
    EXPECT_NEAR(dgz, std::cosh(0.5 * z), 4e-16 * dgz) << z;
  }
}

TEST(RiemannSolver, AcousticStatesSatisfyTheJumpRelations) {
  // Solid-like states, |rho/rho0 - 1| ~ 1e-3: the regime where the series branches are taken.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  const double Cs = 60.0, rho0 = 1000.0;
  for (int t = 0; t < 1000; ++t) {
    const RiemannState L{rho0 * (1 + 1e-3 * U(rng)), 0.1 * U(rng)}, R{rho0 * (1 + 1e-3 * U(rng)), 0.1 * U(rng)};
    const RiemannSolution s = solveRiemann(L, R, Cs);
    EXPECT_NEAR(starVelocityFrom(L, s.rho, Cs, +1), s.u, 1e-12);
    EXPECT_NEAR(starVelocityFrom(R, s.rho, Cs, -1), s.u, 1e-12);
    EXPECT_LE(s.iterations, 2);
  }
}

}  // namespace
}  // namespace gsph
