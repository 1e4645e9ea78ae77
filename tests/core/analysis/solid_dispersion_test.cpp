// Dispersion relation of the solid scheme (analysis/solid_dispersion.hpp): the fluid limit against
// the fluid analyser, the continuum sound speeds at small k, J affine in P0, the sign of the
// dissipative terms, and input validation.
#include <gtest/gtest.h>

#include <cstdio>

#include <cmath>
#include <numbers>

#include "gsph/analysis/dispersion.hpp"
#include "gsph/analysis/solid_dispersion.hpp"
#include "gsph/analysis/solid_growth.hpp"
#include "gsph/analysis/solid_stability_table.hpp"
#include "gsph/errors.hpp"

namespace gsph {
namespace {

constexpr double pi = std::numbers::pi;

SolidDispersionSpec solid(int d, InterpolationChoice i, GradientCorrection g, double mu, double p0) {
  SolidDispersionSpec s;
  s.dimension = d;
  s.interpolation = i;
  s.gradientCorrection = g;
  s.mu = mu;
  s.p0 = p0;
  return s;
}

// Plain gradient, mu = 0, mean P*: the continuity rate (5.6) is then the time derivative of the
// density sum (1.4) and the solid force with S = 0 is the fluid force (3.2), so every omega^2 of
// the fluid analyser (summation density, evaluateTargets) is an eigenvalue -lambda^2 of J.
TEST(SolidDispersion, FluidLimitHasTheFluidAnalysersOmega2) {
  struct Case {
    int d;
    InterpolationChoice i;
  };
  for (const Case c : {Case{1, InterpolationChoice::Linear}, Case{1, InterpolationChoice::Cubic},
                       Case{1, InterpolationChoice::Quintic}, Case{2, InterpolationChoice::Cubic},
                       Case{2, InterpolationChoice::Linear}}) {
    for (double p0 : {-0.5, 0.5}) {
      const SolidDispersion sol(solid(c.d, c.i, GradientCorrection::Plain, 0.0, p0));
      DispersionSpec f;
      f.dimension = c.d;
      f.interpolation = c.i;
      f.p0 = p0;
      const DispersionRelation fluid(f);
      EXPECT_NEAR(sol.rhoBar(), fluid.rhoBar(), 1e-15);
      for (const Branch& b : dispersionBranches(c.d, c.d == 2)) {
        if (b.direction[1] != 0) continue;  // [10] only: both branches from one J
        for (double frac : {0.25, 0.625, 1.0}) {
          const double k = pi * frac;
          const double want = fluid.omega2(b, k);
          double closest = 1e300;
          for (const SolidMode& m : sol.modes(waveVector(b.direction, k)))
            if (std::abs(m.omega2 - want) < std::abs(closest - want)) closest = m.omega2;
          // Both are central differences of the same sums: the fluid one Richardson-extrapolated
          // (error O(eps^4) at eps = 1e-3), this one O(eps^2) at eps = 1e-5. The quintic's
          // acceleration has the largest higher derivatives in the amplitude: its central
          // difference was 2e-6 off (relative) at eps = 1e-4 and 1.8e-7 at 3e-5, falling as eps^2,
          // so 2e-8 at 1e-5; allowed 1e-7, plus the round-off floor ~1e-16 |sum| / eps ~ 1e-10.
          EXPECT_NEAR(closest, want, 1e-7 * std::abs(want) + 1e-9)
              << c.d << "-D " << toString(c.i) << " p0 " << p0 << " " << b.name << " k " << k;
        }
      }
    }
  }
}

// Small k, P0 = 0: the continuum wave speeds of Hooke's law with the continuity density,
// c_L^2 = Cs^2 + 4 mu / (3 rho) (1-D uniaxial strain, 2-D plane strain) and c_T^2 = mu / rho,
// whatever the interpolation, gradient correction and damping. SPH's dispersion is even in k,
// omega^2 = c^2 k^2 (1 + b k^2 + O(k^4)), so the values at k and 2k extrapolate to c^2 with an
// error O(k^4) (about 1e-4 at k = pi/32 for h = dx).
TEST(SolidDispersion, SmallKGivesTheContinuumWaveSpeeds) {
  const double mu = kPlateShearRatio;
  for (int d : {1, 2}) {
    SolidDispersionSpec s = solid(d, InterpolationChoice::Cubic, GradientCorrection::Bilinear, mu, 0.0);
    s.shearDamping = 5.0;
    const SolidDispersion sol(s);
    const double rho = sol.rhoBar();
    auto speed2 = [&](double k, char kind) {
      double best = 0;
      for (const SolidMode& m : sol.modes(waveVector({1, 0, 0}, k)))
        if (m.kind[0] == kind) best = std::max(best, m.frequency);
      return best * best / (k * k);
    };
    const double k = pi / 32;
    const double cL2 = (4 * speed2(k, 'L') - speed2(2 * k, 'L')) / 3;
    EXPECT_NEAR(cL2, 1.0 + 4.0 * mu / (3.0 * rho), 1e-3) << d << "-D";
    if (d == 2) {
      const double cT2 = (4 * speed2(k, 'T') - speed2(2 * k, 'T')) / 3;
      EXPECT_NEAR(cT2, mu / rho, 1e-3);
    }
  }
}

// J depends on P0 only through P = Cs^2 (rho - rho0_eos) (solid_stability_table.hpp): the value at
// P0 = 0.2 is the linear interpolation of those at -0.5 and 0.5, velocity terms included.
TEST(SolidDispersion, BlochMatrixIsAffineInThePreStress) {
  for (InterfacePressure ps : {InterfacePressure::Mean, InterfacePressure::Riemann}) {
    SolidDispersionSpec s = solid(2, InterpolationChoice::Cubic, GradientCorrection::Bilinear, kPlateShearRatio, -0.5);
    s.shearDamping = 5.0;
    s.interfacePressure = ps;
    const std::array<double, 3> k = waveVector({1, 1, 0}, pi * std::sqrt(2.0) * 0.625);
    const Eigen::MatrixXcd Jm = SolidDispersion(s).blochMatrix(k);
    s.p0 = 0.5;
    const Eigen::MatrixXcd Jp = SolidDispersion(s).blochMatrix(k);
    s.p0 = 0.2;
    const Eigen::MatrixXcd J = SolidDispersion(s).blochMatrix(k);
    const Eigen::MatrixXcd interp = Jm + 0.7 * (Jp - Jm);
    // Central differences at eps = 1e-5: O(eps^2) relative to the entries, O(eps) for the Riemann
    // solver's velocity columns, whose second derivative jumps between shock and rarefaction at rest.
    EXPECT_LT((J - interp).cwiseAbs().maxCoeff(), (ps == InterfacePressure::Mean ? 1e-8 : 1e-5) * J.cwiseAbs().maxCoeff());
    EXPECT_GT((Jp - Jm).cwiseAbs().maxCoeff(), 1e-3);  // P0 does enter
  }
}

// J(k) is a property of the infinite lattice: computed from the impulse response of its own
// minimal slab or of a longer slab shared with other wave vectors (k = pi/4 on 8 cells alone, on
// 24 cells with pi/3 and pi/4 (1, 1) in 2-D), the matrices agree. A wrong Bloch phase, a missed
// periodic image or an impulse reaching its own image would make them differ.
TEST(SolidDispersion, BlochMatrixDoesNotDependOnTheSlab) {
  for (int d : {1, 2}) {
    SolidDispersionSpec s = solid(d, InterpolationChoice::Cubic, GradientCorrection::Bilinear, kPlateShearRatio, -0.3);
    s.shearDamping = 5.0;
    s.interfacePressure = InterfacePressure::Riemann;
    s.kappa = 3.0;
    const SolidDispersion sd(s);
    const std::array<double, 3> k{pi / 4, d == 2 ? pi / 4 : 0.0, 0.0};
    const std::array<double, 3> other{pi / 3, 0.0, 0.0};
    const Eigen::MatrixXcd alone = sd.blochMatrix(k);
    const std::vector<Eigen::MatrixXcd> shared = sd.blochMatrices({other, k});
    ASSERT_EQ(shared.size(), 2u);
    EXPECT_LT((shared[1] - alone).cwiseAbs().maxCoeff(), 1e-7 * alone.cwiseAbs().maxCoeff()) << d << "-D";
    EXPECT_LT((shared[0] - sd.blochMatrix(other)).cwiseAbs().maxCoeff(), 1e-7 * alone.cwiseAbs().maxCoeff()) << d << "-D";
    EXPECT_GT(alone.imag().cwiseAbs().maxCoeff(), 1e-3);  // the phases matter: J is not real here
  }
}

// Mean P*, no damping, P0 = 0: a conservative linear system (the force is the adjoint of the
// corrected gradient, docs/elastic.md), so no mode grows or decays. The shear damping and the
// Riemann P* are dissipative (a force against the relative velocity): no mode grows, some decay.
TEST(SolidDispersion, DissipativeTermsOnlyDamp) {
  const std::array<double, 3> k = waveVector({1, 0, 0}, pi * 0.75);
  SolidDispersionSpec s = solid(2, InterpolationChoice::Linear, GradientCorrection::Bilinear, kPlateShearRatio, 0.0);
  double maxAbs = 0;
  for (const SolidMode& m : SolidDispersion(s).modes(k)) maxAbs = std::max(maxAbs, std::abs(m.growth));
  EXPECT_LT(maxAbs, 1e-6);
  for (int variant = 0; variant < 2; ++variant) {
    SolidDispersionSpec d = s;
    if (variant == 0) d.shearDamping = 5.0;
    else d.interfacePressure = InterfacePressure::Riemann;
    const std::vector<SolidMode> ms = SolidDispersion(d).modes(k);
    EXPECT_LT(ms.front().growth, 1e-7) << variant;
    EXPECT_LT(ms.back().growth, -1e-3) << variant;
  }
}

TEST(SolidDispersion, RefusesBadInput) {
  SolidDispersionSpec s = solid(2, InterpolationChoice::Cubic, GradientCorrection::Plain, 0.1, 0.0);
  s.shearDamping = 1.0;
  try {
    SolidDispersion x(s);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("shear_damping"), std::string::npos);
  }
  s.shearDamping = 0;
  s.p0 = -0.99;
  EXPECT_THROW(SolidDispersion{s}, InvalidArgument);
  s.p0 = 0;
  s.mu = -1;
  EXPECT_THROW(SolidDispersion{s}, InvalidArgument);
}

}  // namespace
}  // namespace gsph

namespace gsph {
namespace {

// The table's rows in the fluid limit (plain gradient, mu = 0, mean P*): the largest growth rate at
// each P0, read off the Bloch matrix interpolated in P0 between -0.5 and 0.5, equals
// max_k sqrt(-omega^2) of the fluid analyser on the same k grid, also at P0 = -0.3, which the
// table does not compute directly.
TEST(SolidStabilityTable, FluidLimitRowHasTheFluidAnalysersGrowthRates) {
  SolidTableOptions o;
  o.nk = 8;
  o.p0Step = 0.1;
  const SolidTableRow row = computeSolidTableRow(o, 1, InterpolationChoice::Linear, GradientCorrection::Plain, 0.0);
  for (double p0 : {-0.5, -0.3, 0.4}) {
    DispersionSpec f;
    f.dimension = 1;
    f.interpolation = InterpolationChoice::Linear;
    f.p0 = p0;
    const DispersionRelation fluid(f);
    const Branch b = dispersionBranches(1, false).front();
    double rate = 0;
    for (double k : kGrid(b, o.nk)) rate = std::max(rate, std::sqrt(std::max(0.0, -fluid.omega2(b, k))));
    std::size_t q = 0;
    while (std::abs(row.p0[q] - p0) > 1e-9) ++q;
    // Stable cells: the neutral modes' Re lambda is round-off (below 1e-6, header of the table).
    EXPECT_NEAR(std::max(row.growth[q], 0.0), rate, rate > 0 ? 1e-6 * rate : 1e-6) << p0;
  }
  // Linear Godunov SPH: unstable at every P0 < 0, stable at P0 > 0 (docs/stability.md, 1-D).
  EXPECT_LT(row.stableNegative, 0.1);
  EXPECT_NEAR(row.stablePositive, 0.9, 1e-12);
}

// Theory against simulation (coarse CI version of `gsph-stability solid-confirm --cases`).
TEST(SolidGrowthIntegration, PerturbedSolidLatticeGrowsAsPredicted) {
  SolidGrowthSpec g;
  g.scheme = solid(2, InterpolationChoice::Cubic, GradientCorrection::Bilinear, 0.0, -0.5);
  g.scheme.kappa = 4.05;
  g.n = 16;
  g.tMax = 40;
  const SolidGrowthMeasurement m = measureSolidGrowth(g);
  EXPECT_GT(m.predictedRate, 0.3);
  EXPECT_TRUE(m.pass) << "predicted " << m.predictedRate << " measured " << m.measuredRate;
  // 1-D quintic at P0 = -0.2: predicted stable; bounded over 100 Delta x / Cs.
  g.scheme = solid(1, InterpolationChoice::Quintic, GradientCorrection::Bilinear, 0.0, -0.2);
  g.scheme.kappa = 4.05;
  g.n = 32;
  g.tMax = 100;
  const SolidGrowthMeasurement s = measureSolidGrowth(g);
  EXPECT_LT(s.predictedRate, kSolidUnstableRate);
  EXPECT_TRUE(s.pass) << "late ln growth " << s.lnLateGrowth;
}

// Second-order Riemann states (4.10) for solids: their Bloch matrix (the acceleration pass's states
// from the rates pass's L) against the engine's time integration, at a growing case.
TEST(SolidGrowthIntegration, SecondOrderStatesGrowAsPredicted) {
  SolidGrowthSpec g;
  g.scheme = solid(2, InterpolationChoice::Cubic, GradientCorrection::Bilinear, 0.0, -0.5);
  g.scheme.interfacePressure = InterfacePressure::Riemann;
  g.scheme.reconstruction = Reconstruction::Second;
  g.scheme.kappa = 4.05;
  g.n = 16;
  g.tMax = 40;
  const SolidGrowthMeasurement m = measureSolidGrowth(g);
  std::printf("second-order states: predicted %.4f measured %.4f\n", m.predictedRate, m.measuredRate);
  EXPECT_GT(m.predictedRate, 0.05);
  EXPECT_TRUE(m.pass) << "predicted " << m.predictedRate << " measured " << m.measuredRate;
  g.scheme.reconstruction = Reconstruction::First;
  const SolidGrowthMeasurement f = measureSolidGrowth(g);
  std::printf("first-order states: predicted %.4f measured %.4f\n", f.predictedRate, f.measuredRate);
  EXPECT_TRUE(f.pass) << "predicted " << f.predictedRate << " measured " << f.measuredRate;
}

}  // namespace
}  // namespace gsph
