// The fallback counts of the run health (docs/equations.md (3.11), (5.8)): pairs whose spline V
// went negative, against a brute-force count over all pairs that samples each spline on its
// segment; particles whose corrected gradient fell below its order, against the geometry of a
// plate two layers thick, where y^2 = dy y over every particle's neighbours (singular moments).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "gsph/diagnostics/run_health.hpp"
#include "gsph/elastic/corrected_gradient.hpp"
#include "gsph/engine.hpp"
#include "polynomial_support.hpp"

namespace gsph {
namespace {

RunSpec plateSpec(int dimension, int nThickness, double correction, double tEnd) {
  RunSpec spec;
  spec.scene = "plate";
  spec.dimension = dimension;
  spec.sceneParameters = {{"n_thickness", nThickness}, {"gradient_correction", correction}};
  spec.tEnd = tEnd;
  spec.allowUnstable = true;  // 3-D solids at P = 0 (docs/elastic.md)
  return spec;
}

TEST(FallbackCounts, NegativeVolumePairsEqualABruteForceCount) {
  // The 3-D strip at n = 4 starts with steep one-sided density gradients on its edges.
  Engine engine = Engine::fromSpec(plateSpec(3, 4, 4, 1e-3));
  engine.visit([](auto& sim) {
    constexpr int D = std::decay_t<decltype(sim.particles().x[0])>::RowsAtCompileTime;
    const auto& p = sim.particles();
    const auto& f = sim.forces();
    const SchemeOptions& o = f.scheme();
    const double rc2 = f.cutoff() * f.cutoff();
    std::uint64_t brute = 0, undecided = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::size_t j = i + 1; j < p.size(); ++j) {
        const Vec<D> xij = f.box().minimumImage(Vec<D>(p.x[i] - p.x[j]));
        const double r2 = xij.squaredNorm();
        if (r2 > rc2 || r2 == 0.0) continue;
        const PairParticle<D> a = makePairParticle<D>(p.v[i], p.rho[i], p.P[i], p.gradV[i], p.hessV[i]);
        const PairParticle<D> b = makePairParticle<D>(p.v[j], p.rho[j], p.P[j], p.gradV[j], p.hessV[j]);
        const double ds = std::sqrt(r2);
        const Vec<D> e = xij / ds;
        const Interpolation interp = resolveInterpolation(o, interfacePressure<D>(o.interfacePressure, a, b, e, f.eos()));
        if (interp == Interpolation::Linear) continue;
        const AxisState si{a.V, e.dot(a.gradV), e.dot(a.hessV * e)}, sj{b.V, e.dot(b.gradV), e.dot(b.hessV * e)};
        const AxisPolynomial poly = interp == Interpolation::Cubic ? cubicInterpolant(si, sj, ds) : quinticInterpolant(si, sj, ds);
        double lowest = INFINITY;
        for (int q = 0; q <= 4000; ++q) lowest = std::min(lowest, evaluatePolynomial(poly, ds * (q / 4000.0 - 0.5)));
        if (std::abs(lowest) < 1e-9 * a.V) ++undecided;
        if (lowest < 0.0) ++brute;
      }
    const HealthSample s = HealthMonitor<D>(sim).sample(sim);
    EXPECT_GT(brute, 0u);
    EXPECT_EQ(undecided, 0u);
    EXPECT_EQ(s.negativeVolumePairs, brute);
  });
}

TEST(FallbackCounts, TwoLayerPlateDropsTheQuadraticOrderEverywhere) {
  // n = 2: every particle's neighbours lie on two y-levels, so y^2 = dy y on them and the
  // quadratic moments are singular: all 50 particles (25 x 2) fall to order 1.
  // (Explicit linear V with allow_unstable skips the solid table at set-up; V plays no part here.)
  RunSpec twoLayers = plateSpec(2, 2, 2, 1e-3), sixLayers = plateSpec(2, 6, 4, 1e-3);
  twoLayers.interpolation = sixLayers.interpolation = InterpolationChoice::Linear;
  Engine two = Engine::fromSpec(twoLayers);
  two.visit([](auto& sim) {
    sim.advance();
    constexpr int D = std::decay_t<decltype(sim.particles().x[0])>::RowsAtCompileTime;
    const HealthSample s = HealthMonitor<D>(sim).sample(sim);
    EXPECT_EQ(s.gradientOrderDrops, sim.particles().size());
    EXPECT_EQ(sim.particles().size(), 50u);
  });
  // n = 6, bilinear: three or more layers everywhere, reciprocal condition 5e-3 to 9e-3 (5.8).
  Engine six = Engine::fromSpec(sixLayers);
  six.visit([](auto& sim) {
    sim.advance();
    EXPECT_EQ(sim.diagnostics().gradientOrderDrops, 0u);
  });
}

TEST(FallbackCounts, WeightsReportTheOrderTheyHave) {
  using CG = CorrectedGradient<2>;
  // Moments of a square lattice's first two shells (unit weights): full rank.
  CG::Moments M = CG::Moments::Zero();
  for (int a = -2; a <= 2; ++a)
    for (int b = -2; b <= 2; ++b)
      if (a || b) CG::accumulateMoments(M, 1.0, CG::basis(Vec<2>(a, b), 1.0), GradientCorrection::Quadratic);
  GradientCorrection used = GradientCorrection::Plain;
  CG::weights(M, GradientCorrection::Bilinear, 0.0, 1.0, 1.0, &used);
  EXPECT_EQ(used, GradientCorrection::Bilinear);
  CG::weights(M, GradientCorrection::SignAware, 1.0, 1.0, 1.0, &used);
  EXPECT_EQ(used, GradientCorrection::Quadratic);
  CG::weights(M, GradientCorrection::SignAware, -1.0, 1.0, 1.0, &used);
  EXPECT_EQ(used, GradientCorrection::Linear);
  EXPECT_EQ(CG::intendedOrder(GradientCorrection::SignAware, -1.0), GradientCorrection::Linear);
  // One row of particles (all y = 0): the y moments vanish, even the linear block is singular.
  CG::Moments row = CG::Moments::Zero();
  for (int a = -2; a <= 2; ++a)
    if (a) CG::accumulateMoments(row, 1.0, CG::basis(Vec<2>(a, 0), 1.0), GradientCorrection::Quadratic);
  CG::weights(row, GradientCorrection::Bilinear, 0.0, 1.0, 1.0, &used);
  EXPECT_EQ(used, GradientCorrection::Plain);
}

}  // namespace
}  // namespace gsph
